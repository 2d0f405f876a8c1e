#pragma once
// Bins grains into cells at least one interaction range wide, and orders the grains by cell.
// After `Particles::permute(order())` the grains of cell c are the contiguous index range
// [cell_begin(c), cell_end(c)), which is what the neighbour search and the memory locality
// of the force kernel rely on.
#include "core/channel.hpp"
#include "core/particles.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace chuteflow::core {

class CellGrid {
public:
    // Computes the binning of `p`; `min_cell` is the smallest admissible cell edge.
    void bin(const Particles& p, const Channel& channel, double min_cell);

    // New index -> current index: the permutation that sorts grains by cell.
    const std::vector<std::uint32_t>& order() const { return order_; }
    std::uint32_t cell_begin(std::size_t c) const { return start_[c]; }
    std::uint32_t cell_end(std::size_t c) const { return start_[c + 1]; }
    std::array<int, 3> dims() const { return {nx_, ny_, nz_}; }
    // Cells are ordered y-major: a contiguous range of grains is a slab across the channel
    // holding whole columns (base, core, gas), so that the threads' blocks have similar
    // work and share only a thin interface of partners.
    std::size_t cell_index(int cx, int cy, int cz) const {
        return (static_cast<std::size_t>(cy) * nz_ + cz) * nx_ + cx;
    }
    // Cell of the grain that sorts to position i (i.e. of grain i once permuted).
    std::uint32_t sorted_cell(std::size_t i) const { return sorted_cell_[i]; }
    std::array<int, 3> cell_coordinates(std::size_t c) const {
        const int cx = static_cast<int>(c % nx_), rest = static_cast<int>(c / nx_);
        return {cx, rest / nz_, rest % nz_};
    }
    // The distinct cells adjacent to (and including) `c` along one axis, periodic or not.
    static int adjacent(int c, int n, bool periodic, std::array<int, 3>& out);

private:
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::uint32_t> start_;
    std::vector<std::uint32_t> order_;
    std::vector<std::uint32_t> cell_of_;
    std::vector<std::uint32_t> sorted_cell_;
};

} // namespace chuteflow::core
