#pragma once
// Storage for the per-grain and per-pair arrays that the kernels stream side by side.
//
// malloc serves large blocks with fresh mappings, so every such block starts at the same
// offset within a page, and element i of every array falls into the same L1 cache set. The
// integration pass streams ~25 arrays at once, more than the L1's ways: the streams then
// evict each other's lines before they are used up. (Measured on this project's 2-core EPYC
// VM: one loop over 32 arrays of 10^6 doubles costs 81 ns per element with page-aligned
// arrays and 10 ns with staggered ones.) This allocator shifts each large block by a
// different number of cache lines, so that side-by-side streams spread over the sets, and
// starts every block on a cache line (the engine splits the grains between threads on line
// boundaries, so that every thread's vector loops load whole lines).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace chuteflow::core {

namespace detail {
inline constexpr std::size_t kCacheLine = 64;
inline constexpr std::size_t kStaggerLines = 64;       // a page's worth of L1 sets
inline constexpr std::size_t kStaggerFrom = 64 * 1024; // smaller blocks are not staggered
// A header before each block: the pointer operator new returned.
inline constexpr std::size_t kHeader = kCacheLine;

inline std::size_t next_stagger() {
    static std::atomic<std::size_t> count{0};
    // 23 is prime to 64: successive blocks visit every line offset before one repeats.
    return (count.fetch_add(1, std::memory_order_relaxed) * 23 % kStaggerLines) * kCacheLine;
}
} // namespace detail

template <typename T>
class StaggeredAllocator {
public:
    using value_type = T;
    StaggeredAllocator() = default;
    template <typename U>
    StaggeredAllocator(const StaggeredAllocator<U>&) noexcept {}

    // Every block starts on a cache line; large ones are staggered.
    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        const std::size_t shift = bytes < detail::kStaggerFrom ? 0 : detail::next_stagger();
        auto* raw = static_cast<std::byte*>(
            ::operator new (detail::kHeader + shift + bytes, std::align_val_t{detail::kCacheLine}));
        std::byte* data = raw + detail::kHeader + shift;
        *reinterpret_cast<std::byte**>(data - sizeof(std::byte*)) = raw;
        return reinterpret_cast<T*>(data);
    }

    void deallocate(T* p, std::size_t) noexcept {
        auto* data = reinterpret_cast<std::byte*>(p);
        ::operator delete (*reinterpret_cast<std::byte**>(data - sizeof(std::byte*)),
                           std::align_val_t{detail::kCacheLine});
    }

    template <typename U>
    bool operator==(const StaggeredAllocator<U>&) const noexcept {
        return true;
    }
};

// A per-grain (or per-pair) array of the engine.
template <typename T>
using GrainVector = std::vector<T, StaggeredAllocator<T>>;

} // namespace chuteflow::core
