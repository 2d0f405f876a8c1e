// The engine's array storage: large blocks start at different cache-line offsets within a
// page (so that streamed arrays do not share L1 sets), and hold their data like any vector.
#include "core/staggered_allocator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>

using chuteflow::core::GrainVector;

TEST(StaggeredAllocator, LargeArraysSpreadOverTheCacheLinesOfAPage) {
    std::vector<GrainVector<double>> arrays(32);
    std::set<std::uintptr_t> offsets;
    for (std::size_t k = 0; k < arrays.size(); ++k) {
        arrays[k].assign(100000, static_cast<double>(k));
        const auto address = reinterpret_cast<std::uintptr_t>(arrays[k].data());
        EXPECT_EQ(address % 64, 0u);
        offsets.insert(address % 4096 / 64);
    }
    // 32 successive blocks take 32 distinct line offsets.
    EXPECT_EQ(offsets.size(), arrays.size());
    for (std::size_t k = 0; k < arrays.size(); ++k) {
        EXPECT_EQ(arrays[k].front(), static_cast<double>(k));
        EXPECT_EQ(arrays[k].back(), static_cast<double>(k));
    }
}

TEST(StaggeredAllocator, SmallArraysStartOnACacheLineToo) {
    for (std::size_t n : {1, 7, 100, 5000}) {
        GrainVector<double> v(n, 1.0);
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0u) << n;
    }
}

TEST(StaggeredAllocator, GrowsCopiesAndSwapsLikeAVector) {
    GrainVector<std::uint32_t> v;
    for (std::uint32_t i = 0; i < 200000; ++i) v.push_back(i); // small blocks, then large
    GrainVector<std::uint32_t> w = v, empty;
    w.swap(empty);
    EXPECT_TRUE(w.empty());
    ASSERT_EQ(empty.size(), 200000u);
    for (std::uint32_t i = 0; i < 200000; i += 9973) EXPECT_EQ(empty[i], i);
    EXPECT_EQ(empty, v);
}
