#include "analysis/energy_tables.hpp"

#include "analysis/realizations.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dem::analysis {

namespace {

void require_task_count(std::size_t n_values, const TaskGrid& grid, const char* what) {
    if (grid.n_realizations == 0 || grid.n_models == 0 || grid.n_v == 0 || grid.n_b == 0) {
        std::ostringstream os;
        os << what << ": task grid " << grid.n_realizations << " x " << grid.n_models << " x "
           << grid.n_v << " x " << grid.n_b
           << " (realizations x models x v x b) has an empty dimension; all must be >= 1";
        throw std::invalid_argument(os.str());
    }
    if (n_values != grid.n_tasks()) {
        std::ostringstream os;
        os << what << ": " << n_values << " per-task values for a grid of " << grid.n_tasks()
           << " tasks; the lengths must be equal";
        throw std::invalid_argument(os.str());
    }
}

}  // namespace

std::size_t TaskGrid::n_tasks() const { return n_realizations * n_models * n_v * n_b; }

std::size_t TaskGrid::task(std::size_t realization, std::size_t model, std::size_t v,
                           std::size_t b) const {
    return ((realization * n_models + model) * n_v + v) * n_b + b;
}

std::vector<double> with_missing_as_nan(std::span<const double> values,
                                        std::span<const std::uint8_t> task_done) {
    if (values.size() != task_done.size()) {
        std::ostringstream os;
        os << "with_missing_as_nan: " << values.size() << " values for " << task_done.size()
           << " task flags; the lengths must be equal";
        throw std::invalid_argument(os.str());
    }
    std::vector<double> out(values.begin(), values.end());
    for (std::size_t t = 0; t < out.size(); ++t) {
        if (task_done[t] == 0) out[t] = std::numeric_limits<double>::quiet_NaN();
    }
    return out;
}

std::vector<std::vector<std::vector<double>>> b2_mean_curves(std::span<const double> values,
                                                             const TaskGrid& grid,
                                                             std::span<const double> b_off2,
                                                             B2Rule rule) {
    require_task_count(values.size(), grid, "b2_mean_curves");
    if (b_off2.size() != grid.n_b) {
        std::ostringstream os;
        os << "b2_mean_curves: B_off^2 grid of " << b_off2.size() << " points for a task grid with "
           << "n_b = " << grid.n_b << "; they must be equal";
        throw std::invalid_argument(os.str());
    }
    const std::vector<double> w = b2_weights(b_off2, rule);
    std::vector<std::vector<std::vector<double>>> curves(
        grid.n_models,
        std::vector<std::vector<double>>(grid.n_realizations, std::vector<double>(grid.n_v)));
    for (std::size_t m = 0; m < grid.n_models; ++m) {
        for (std::size_t r = 0; r < grid.n_realizations; ++r) {
            for (std::size_t v = 0; v < grid.n_v; ++v) {
                // the n_b values of one column are contiguous in task order
                curves[m][r][v] = weighted_mean(w, values.subspan(grid.task(r, m, v, 0), grid.n_b));
            }
        }
    }
    return curves;
}

std::vector<std::vector<double>> b2_mean_table(std::span<const double> values,
                                               const TaskGrid& grid,
                                               std::span<const double> b_off2, B2Rule rule) {
    const auto curves = b2_mean_curves(values, grid, b_off2, rule);
    std::vector<std::vector<double>> table;
    table.reserve(grid.n_models);
    // a NaN curve value (missing column) makes that point's mean NaN
    for (const auto& model_curves : curves) table.push_back(curve_statistics(model_curves).mean);
    return table;
}

std::vector<std::vector<bool>> complete_columns(std::span<const double> values,
                                                const TaskGrid& grid) {
    require_task_count(values.size(), grid, "complete_columns");
    std::vector<std::vector<bool>> complete(grid.n_models, std::vector<bool>(grid.n_v, true));
    for (std::size_t r = 0; r < grid.n_realizations; ++r) {
        for (std::size_t m = 0; m < grid.n_models; ++m) {
            for (std::size_t v = 0; v < grid.n_v; ++v) {
                for (std::size_t b = 0; b < grid.n_b; ++b) {
                    if (std::isnan(values[grid.task(r, m, v, b)])) complete[m][v] = false;
                }
            }
        }
    }
    return complete;
}

}  // namespace dem::analysis
