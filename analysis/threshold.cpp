#include "analysis/threshold.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dem::analysis {

namespace {

[[noreturn]] void throw_bad_velocity(std::size_t index, double value, const char* rule) {
    std::ostringstream os;
    os.precision(std::numeric_limits<double>::max_digits10);  // the value exactly as given
    os << "velocity grid: v_col[" << index << "] = " << value << " m/s violates the rule: "
       << rule;
    throw std::invalid_argument(os.str());
}

void validate_velocity_grid(std::span<const double> v_col) {
    for (std::size_t i = 0; i < v_col.size(); ++i) {
        if (!(std::isfinite(v_col[i]) && v_col[i] > 0.0)) {
            throw_bad_velocity(i, v_col[i], "every velocity is finite and > 0");
        }
        if (i > 0 && !(v_col[i] > v_col[i - 1])) {
            throw_bad_velocity(i, v_col[i], "strictly increasing (greater than the one before)");
        }
    }
}

}  // namespace

double fragmentation_velocity(std::span<const double> v_col, std::span<const double> f_gro_mean) {
    if (v_col.size() != f_gro_mean.size()) {
        std::ostringstream os;
        os << "fragmentation_velocity: " << f_gro_mean.size() << " values of <f_gro> for "
           << v_col.size() << " velocities; the lengths must be equal";
        throw std::invalid_argument(os.str());
    }
    validate_velocity_grid(v_col);

    constexpr double none = std::numeric_limits<double>::quiet_NaN();
    const std::span<const double> f = f_gro_mean;
    bool seen_positive = false;   // some f_i > 0 since the last negative value
    std::size_t last_positive = 0;  // i: the latest f_i > 0
    for (std::size_t j = 0; j < f.size(); ++j) {
        if (std::isnan(f[j])) return none;  // a missing value could hide the first crossing
        if (f[j] > 0.0) {
            seen_positive = true;
            last_positive = j;
        } else if (f[j] < 0.0) {
            if (seen_positive) {
                const std::size_t i = last_positive;
                if (j > i + 1) return v_col[i + 1];  // f reaches exactly 0 on the grid first
                const double log_vi = std::log10(v_col[i]);
                const double log_vj = std::log10(v_col[j]);
                // [physics.md §8.4]; f_i > 0 > f_j, so the fraction lies in (0, 1)
                const double log_v_fra = log_vi + (log_vj - log_vi) * f[i] / (f[i] - f[j]);
                return std::pow(10.0, log_v_fra);
            }
        }
        // f[j] == 0: neither sign; a positive run stays open until a value of either sign.
    }
    return none;
}

}  // namespace dem::analysis
