#include "engine/outcome/fragments.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "engine/core/check.hpp"

namespace dem {

Fragments find_fragments(std::size_t n,
                         std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs) {
    DEM_CHECK(n <= std::numeric_limits<std::uint32_t>::max(),
              "find_fragments: n = " + std::to_string(n) + " does not fit 32-bit indices");
    std::vector<std::uint32_t> parent(n);      // union–find forest [index]
    std::vector<std::size_t> tree_size(n, 1);  // size of the tree under each root [1]
    for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);

    const auto find = [&parent](std::uint32_t i) {
        std::uint32_t root = i;
        while (parent[root] != root) root = parent[root];
        while (parent[i] != root) {  // path compression
            const std::uint32_t up = parent[i];
            parent[i] = root;
            i = up;
        }
        return root;
    };

    for (const auto& [i, j] : pairs) {
        DEM_CHECK(i < n && j < n, "find_fragments: pair (" + std::to_string(i) + ", " +
                                      std::to_string(j) +
                                      ") names a particle >= n = " + std::to_string(n));
        std::uint32_t a = find(i), b = find(j);
        if (a == b) continue;
        if (tree_size[a] < tree_size[b] || (tree_size[a] == tree_size[b] && b < a)) std::swap(a, b);
        parent[b] = a;  // union by size: the smaller tree goes under the larger
        tree_size[a] += tree_size[b];
    }

    Fragments out;
    out.label.resize(n);
    constexpr std::uint32_t unlabelled = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> label_of_root(n, unlabelled);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t root = find(static_cast<std::uint32_t>(i));
        if (label_of_root[root] == unlabelled) {
            label_of_root[root] = static_cast<std::uint32_t>(out.size.size());
            out.size.push_back(0);
        }
        out.label[i] = label_of_root[root];
        ++out.size[out.label[i]];
    }

    std::vector<std::size_t> sizes = out.size;
    std::sort(sizes.begin(), sizes.end());
    for (std::size_t s : sizes) {
        if (!out.spectrum.empty() && out.spectrum.back().first == s) {
            ++out.spectrum.back().second;
        } else {
            out.spectrum.emplace_back(s, 1);
        }
    }
    out.largest = sizes.empty() ? 0 : sizes.back();
    return out;
}

double growth_efficiency(std::size_t n_lar, std::size_t n_tar, std::size_t n_pro) {
    DEM_CHECK(n_pro > 0, "growth_efficiency: N_pro = 0");
    DEM_CHECK(n_lar <= n_tar + n_pro,
              "growth_efficiency: N_lar = " + std::to_string(n_lar) +
                  " exceeds N_tar + N_pro = " + std::to_string(n_tar + n_pro));
    return (static_cast<double>(n_lar) - static_cast<double>(n_tar)) / static_cast<double>(n_pro);
}

}  // namespace dem
