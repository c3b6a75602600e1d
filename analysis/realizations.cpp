#include "analysis/realizations.hpp"

#include "analysis/threshold.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dem::analysis {

SampleStatistics sample_statistics(std::span<const double> values) {
    if (values.empty()) {
        throw std::invalid_argument("sample_statistics: no values; at least one is needed");
    }
    const auto n = static_cast<double>(values.size());
    double sum = 0.0;
    for (double x : values) sum += x;
    const double mean = sum / n;
    double squares = 0.0;  // Σ (x − mean)², two-pass for accuracy
    for (double x : values) squares += (x - mean) * (x - mean);
    SampleStatistics s;
    s.mean = mean;  // one NaN value makes the mean NaN, and through `squares` the stderr too
    if (values.size() == 1) {
        s.standard_error = std::isnan(mean) ? mean : 0.0;
    } else {
        s.standard_error = std::sqrt(squares / (n - 1.0)) / std::sqrt(n);
    }
    s.n_used = values.size();
    return s;
}

SampleStatistics sample_statistics_excluding_nan(std::span<const double> values) {
    std::vector<double> kept;
    kept.reserve(values.size());
    for (double x : values) {
        if (!std::isnan(x)) kept.push_back(x);
    }
    SampleStatistics s;
    if (kept.empty()) {
        s.mean = std::numeric_limits<double>::quiet_NaN();
        s.standard_error = std::numeric_limits<double>::quiet_NaN();
    } else {
        s = sample_statistics(kept);
    }
    s.n_excluded = values.size() - kept.size();
    return s;
}

CurveStatistics curve_statistics(const std::vector<std::vector<double>>& curves) {
    if (curves.empty()) {
        throw std::invalid_argument("curve_statistics: no curves; at least one is needed");
    }
    const std::size_t n_points = curves.front().size();
    for (std::size_t r = 0; r < curves.size(); ++r) {
        if (curves[r].size() != n_points) {
            std::ostringstream os;
            os << "curve_statistics: realization " << r << " has " << curves[r].size()
               << " points, realization 0 has " << n_points << "; all must be equal";
            throw std::invalid_argument(os.str());
        }
    }
    CurveStatistics out;
    out.mean.resize(n_points);
    out.standard_error.resize(n_points);
    std::vector<double> column(curves.size());
    for (std::size_t i = 0; i < n_points; ++i) {
        for (std::size_t r = 0; r < curves.size(); ++r) column[r] = curves[r][i];
        const SampleStatistics s = sample_statistics(column);
        out.mean[i] = s.mean;
        out.standard_error[i] = s.standard_error;
    }
    return out;
}

FragmentationVelocityStatistics fragmentation_velocity_statistics(
    std::span<const double> v_col, const std::vector<std::vector<double>>& curves) {
    FragmentationVelocityStatistics out;
    out.per_realization.reserve(curves.size());
    for (const auto& curve : curves) {
        out.per_realization.push_back(fragmentation_velocity(v_col, curve));
    }
    out.statistics = sample_statistics_excluding_nan(out.per_realization);
    return out;
}

}  // namespace dem::analysis
