#include "analysis/spectra.hpp"

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dem::analysis {

namespace {

struct Fragments {
    std::int64_t size = 0;   ///< particles per fragment
    std::int64_t count = 0;  ///< fragments of that size
};

/// The non-padding (size, count) pairs of one task, validated, sorted by size.
std::vector<Fragments> parse_fragments(std::span<const std::int64_t> fragment_pairs) {
    if (fragment_pairs.size() % 2 != 0) {
        std::ostringstream os;
        os << "fragment list: " << fragment_pairs.size()
           << " entries; (size, count) pairs need an even number";
        throw std::invalid_argument(os.str());
    }
    std::vector<Fragments> out;
    for (std::size_t p = 0; p < fragment_pairs.size() / 2; ++p) {
        const Fragments f{fragment_pairs[2 * p], fragment_pairs[2 * p + 1]};
        if (f.count < 0 || f.size < 0 || (f.count > 0 && f.size < 1)) {
            std::ostringstream os;
            os << "fragment list: pair " << p << " = (size " << f.size << ", count " << f.count
               << ") violates the rule: count >= 0, and size >= 1 where count > 0";
            throw std::invalid_argument(os.str());
        }
        if (f.count > 0) out.push_back(f);
    }
    std::sort(out.begin(), out.end(),
              [](const Fragments& a, const Fragments& b) { return a.size < b.size; });
    return out;
}

std::span<const std::int64_t> task_row(std::span<const std::int64_t> fragments,
                                       std::size_t pairs_per_task, std::size_t task) {
    return fragments.subspan(task * pairs_per_task * 2, pairs_per_task * 2);
}

void require_fragment_shape(std::span<const std::int64_t> fragments, std::size_t pairs_per_task,
                            std::span<const std::uint8_t> task_done, const char* what) {
    if (fragments.size() != task_done.size() * pairs_per_task * 2) {
        std::ostringstream os;
        os << what << ": " << fragments.size() << " fragment entries for " << task_done.size()
           << " tasks of " << pairs_per_task << " (size, count) pairs; expected "
           << task_done.size() * pairs_per_task * 2;
        throw std::invalid_argument(os.str());
    }
}

}  // namespace

std::vector<double> cumulative_counts(std::span<const std::int64_t> fragment_pairs,
                                      std::span<const std::int64_t> sizes) {
    for (std::size_t k = 1; k < sizes.size(); ++k) {
        if (!(sizes[k] > sizes[k - 1])) {
            std::ostringstream os;
            os << "cumulative_counts: sizes[" << k << "] = " << sizes[k]
               << " violates the rule: strictly increasing (greater than " << sizes[k - 1] << ")";
            throw std::invalid_argument(os.str());
        }
    }
    const std::vector<Fragments> sorted = parse_fragments(fragment_pairs);
    std::vector<double> n_cum(sizes.size(), 0.0);
    std::int64_t running = 0;  // Σ size·count over fragments of size ≤ sizes[k], [particles]
    std::size_t next = 0;      // the first fragment not yet counted
    for (std::size_t k = 0; k < sizes.size(); ++k) {
        for (; next < sorted.size() && sorted[next].size <= sizes[k]; ++next) {
            running += sorted[next].size * sorted[next].count;
        }
        n_cum[k] = static_cast<double>(running);
    }
    return n_cum;
}

std::vector<std::int64_t> common_sizes(std::span<const std::int64_t> fragments,
                                       std::size_t pairs_per_task,
                                       std::span<const std::uint8_t> task_done,
                                       std::int64_t n_tot) {
    require_fragment_shape(fragments, pairs_per_task, task_done, "common_sizes");
    if (n_tot < 1) {
        std::ostringstream os;
        os << "common_sizes: n_tot = " << n_tot << "; it must be >= 1";
        throw std::invalid_argument(os.str());
    }
    std::set<std::int64_t> seen{n_tot};
    for (std::size_t t = 0; t < task_done.size(); ++t) {
        if (task_done[t] == 0) continue;
        for (const Fragments& f : parse_fragments(task_row(fragments, pairs_per_task, t))) {
            if (f.size > n_tot) {
                std::ostringstream os;
                os << "common_sizes: task " << t << " has a fragment of size " << f.size
                   << " > n_tot = " << n_tot;
                throw std::invalid_argument(os.str());
            }
            seen.insert(f.size);
        }
    }
    return {seen.begin(), seen.end()};
}

std::vector<std::vector<std::vector<double>>> cumulative_count_table(
    std::span<const std::int64_t> fragments, std::size_t pairs_per_task,
    std::span<const std::uint8_t> task_done, const TaskGrid& grid, std::int64_t n_tot,
    std::span<const std::int64_t> sizes, std::span<const double> b_off2, B2Rule rule) {
    require_fragment_shape(fragments, pairs_per_task, task_done, "cumulative_count_table");
    if (task_done.size() != grid.n_tasks()) {
        std::ostringstream os;
        os << "cumulative_count_table: " << task_done.size() << " task flags for a grid of "
           << grid.n_tasks() << " tasks; the lengths must be equal";
        throw std::invalid_argument(os.str());
    }
    // by_size[k][t] = N_cum(≤sizes[k]) of task t, NaN for a task not done
    const double missing = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::vector<double>> by_size(sizes.size(),
                                             std::vector<double>(grid.n_tasks(), missing));
    for (std::size_t t = 0; t < grid.n_tasks(); ++t) {
        if (task_done[t] == 0) continue;
        const auto row = task_row(fragments, pairs_per_task, t);
        std::int64_t total = 0;  // particles in all fragments [particles]
        for (const Fragments& f : parse_fragments(row)) total += f.size * f.count;
        if (total != n_tot) {
            std::ostringstream os;
            os << "cumulative_count_table: the fragments of task " << t << " hold " << total
               << " particles, but N_cum(<=N_tot) must equal n_tot = " << n_tot;
            throw std::invalid_argument(os.str());
        }
        const std::vector<double> n_cum = cumulative_counts(row, sizes);
        for (std::size_t k = 0; k < sizes.size(); ++k) by_size[k][t] = n_cum[k];
    }
    std::vector<std::vector<std::vector<double>>> table(
        grid.n_models,
        std::vector<std::vector<double>>(grid.n_v, std::vector<double>(sizes.size())));
    for (std::size_t k = 0; k < sizes.size(); ++k) {
        const auto at_size = b2_mean_table(by_size[k], grid, b_off2, rule);  // [model][v]
        for (std::size_t m = 0; m < grid.n_models; ++m) {
            for (std::size_t v = 0; v < grid.n_v; ++v) table[m][v][k] = at_size[m][v];
        }
    }
    return table;
}

}  // namespace dem::analysis
