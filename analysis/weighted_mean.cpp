#include "analysis/weighted_mean.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dem::analysis {

namespace {

[[noreturn]] void throw_bad_grid(std::size_t index, double value, const char* rule) {
    std::ostringstream os;
    os.precision(std::numeric_limits<double>::max_digits10);  // the value exactly as given
    os << "B_off^2 grid: b_off2[" << index << "] = " << value << " violates the rule: " << rule;
    throw std::invalid_argument(os.str());
}

void require_same_length(std::size_t n_weights, std::size_t n_values, const char* what) {
    if (n_weights != n_values) {
        std::ostringstream os;
        os << what << ": " << n_values << " values for " << n_weights
           << " grid points; the lengths must be equal";
        throw std::invalid_argument(os.str());
    }
}

}  // namespace

void validate_b2_grid(std::span<const double> b_off2) {
    if (b_off2.size() < 2) {
        std::ostringstream os;
        os << "B_off^2 grid: " << b_off2.size() << " point(s); at least 2 are needed (0 and 1)";
        throw std::invalid_argument(os.str());
    }
    for (std::size_t k = 0; k < b_off2.size(); ++k) {
        if (!std::isfinite(b_off2[k])) throw_bad_grid(k, b_off2[k], "every point is finite");
    }
    if (b_off2.front() != 0.0) throw_bad_grid(0, b_off2.front(), "the first point is exactly 0");
    for (std::size_t k = 1; k < b_off2.size(); ++k) {
        if (!(b_off2[k] > b_off2[k - 1])) {
            throw_bad_grid(k, b_off2[k], "strictly increasing (greater than the point before)");
        }
    }
    if (b_off2.back() != 1.0) {
        throw_bad_grid(b_off2.size() - 1, b_off2.back(), "the last point is exactly 1");
    }
}

std::vector<double> trapezoid_weights(std::span<const double> b_off2) {
    validate_b2_grid(b_off2);
    const std::size_t n = b_off2.size();
    std::vector<double> w(n, 0.0);
    // Each interval [x_k, x_{k+1}] gives half its width to each of its two end points.
    for (std::size_t k = 0; k + 1 < n; ++k) {
        const double half_width = 0.5 * (b_off2[k + 1] - b_off2[k]);
        w[k] += half_width;
        w[k + 1] += half_width;
    }
    return w;
}

std::vector<double> b2_weights(std::span<const double> b_off2, B2Rule rule) {
    if (rule == B2Rule::Trapezoid) return trapezoid_weights(b_off2);
    validate_b2_grid(b_off2);
    return std::vector<double>(b_off2.size(), 1.0 / static_cast<double>(b_off2.size()));
}

double weighted_mean(std::span<const double> weights, std::span<const double> values) {
    require_same_length(weights.size(), values.size(), "weighted_mean");
    double sum = 0.0;
    for (std::size_t k = 0; k < values.size(); ++k) sum += weights[k] * values[k];
    return sum;
}

double trapezoid_mean(std::span<const double> b_off2, std::span<const double> values) {
    require_same_length(b_off2.size(), values.size(), "trapezoid_mean");
    return weighted_mean(trapezoid_weights(b_off2), values);
}

double plain_mean(std::span<const double> values) {
    if (values.empty()) {
        throw std::invalid_argument("plain_mean: no values; at least one is needed");
    }
    double sum = 0.0;
    for (double x : values) sum += x;
    return sum / static_cast<double>(values.size());
}

}  // namespace dem::analysis
