// Unit tests of engine/core/headroom: a length that creeps up by one element at a time
// reallocates only once per quarter of growth, and resizing keeps and zero-fills like
// std::vector::resize.

#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/headroom.hpp"

namespace dem {
namespace {

TEST(ResizeWithHeadroom, ACreepingLengthReallocatesOncePerQuarterOfGrowth) {
    // The neighbour search's pattern: clear, then resize to a slightly larger count.
    std::vector<double> v;
    int reallocations = 0;
    const double* data = nullptr;
    for (std::size_t n = 1000; n <= 2000; ++n) {
        v.clear();
        resize_with_headroom(v, n);
        if (v.data() != data) {
            ++reallocations;
            data = v.data();
        }
    }
    // Capacities 1250, 1563, 1955, 2445: four allocations. Plain resize after clear() would
    // reallocate at every one of the 1001 lengths.
    EXPECT_EQ(reallocations, 4);
}

TEST(ResizeWithHeadroom, KeepsTheElementsAndValueInitialisesNewOnes) {
    std::vector<int> v{3, 1, 4};
    resize_with_headroom(v, 6);
    EXPECT_EQ(v, (std::vector<int>{3, 1, 4, 0, 0, 0}));
    EXPECT_GE(v.capacity(), 7u);  // 6 + 6/4
    resize_with_headroom(v, 2);
    EXPECT_EQ(v, (std::vector<int>{3, 1}));
}

}  // namespace
}  // namespace dem
