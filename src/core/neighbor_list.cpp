#include "core/neighbor_list.hpp"

#include "core/lanes.hpp"

#include <omp.h>

#include <bit>
#include <utility>

namespace chuteflow::core {

namespace {

// The lanes of a mask as bits (lane l at bit l).
template <class Mask>
[[gnu::always_inline]] inline unsigned lane_bits(const Mask& m) {
    unsigned bits = 0;
    for (std::size_t l = 0; l < Mask::size(); ++l) bits |= static_cast<unsigned>(m[l]) << l;
    return bits;
}

// Appends to `out`, in ascending order, the grains j of the index range [first, last) within
// r_i + r_j + skin of grain i (at xi, ..., ri = r_i + skin): packs of Lanes::size() grains,
// the last one masked past `last` (the grains read there are real ones, tested and dropped),
// and one by one only where a pack would read past the grains. The arithmetic is the scalar
// test's, so the pairs are the same.
void scan_range(std::uint32_t first, std::uint32_t last, const Particles& p, const Channel& channel,
                double xi, double yi, double zi, double ri, std::vector<std::uint32_t>& out) {
    const auto within = [&](auto x, auto y, auto z, auto r) {
        auto dx = xi - x, dy = yi - y;
        const auto dz = zi - z;
        dx = Channel::nearest(dx, channel.length);
        if (channel.periodic_y) dy = Channel::nearest(dy, channel.width);
        const auto cut = ri + r;
        return dx * dx + dy * dy + dz * dz < cut * cut;
    };
    constexpr std::uint32_t w = Lanes::size();
    static const Lanes lane([](auto l) { return static_cast<double>(l); });
    const std::size_t n = p.size();
    std::uint32_t j = first;
    for (; j < last && j + w <= n; j += w) {
        const auto load = [j](const GrainVector<double>& v) {
            return Lanes(v.data() + j, stdx::element_aligned);
        };
        auto hit = within(load(p.x), load(p.y), load(p.z), load(p.radius));
        if (j + w > last) hit = hit && lane < static_cast<double>(last - j);
        for (unsigned bits = lane_bits(hit); bits != 0; bits &= bits - 1)
            out.push_back(j + static_cast<std::uint32_t>(std::countr_zero(bits)));
    }
    for (; j < last; ++j)
        if (within(p.x[j], p.y[j], p.z[j], p.radius[j])) out.push_back(j);
}

// The cells adjacent to (and including) one cell, along each axis: all grains of a cell
// share them, so a row takes the previous row's when its grain is in the same cell.
struct Stencil {
    std::uint32_t cell = ~std::uint32_t{0};
    std::array<int, 3> ax{}, ay{}, az{};
    int kx = 0, ky = 0, kz = 0;

    void at(std::uint32_t c, const CellGrid& grid, const Channel& channel) {
        if (c == cell) return;
        cell = c;
        const auto [nx, ny, nz] = grid.dims();
        const auto [cx, cy, cz] = grid.cell_coordinates(c);
        kx = CellGrid::adjacent(cx, nx, true, ax);
        ky = CellGrid::adjacent(cy, ny, channel.periodic_y, ay);
        kz = CellGrid::adjacent(cz, nz, false, az);
    }
};

// Appends grain i's partners j > i to `out`, visiting adjacent cells in a fixed order, so
// that a row does not depend on how the rows were shared among threads. Cells are ordered
// x fastest (CellGrid::cell_index), so a run of adjacent cells ascending in x is one range of
// grains: scanned at once, it gives the partners in the order of its cells.
void build_row(std::uint32_t i, const Particles& p, const CellGrid& grid, const Channel& channel,
               double skin, Stencil& stencil, std::vector<std::uint32_t>& out) {
    stencil.at(grid.sorted_cell(i), grid, channel);
    const auto& [cell, ax, ay, az, kx, ky, kz] = stencil;
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i] + skin;
    for (int a = 0; a < kz; ++a)
        for (int b = 0; b < ky; ++b)
            for (int d = 0; d < kx;) {
                int e = d + 1; // cells [d, e) consecutive in x
                while (e < kx && ax[e] == ax[e - 1] + 1) ++e;
                const std::uint32_t begin = grid.cell_begin(grid.cell_index(ax[d], ay[b], az[a]));
                const std::uint32_t end = grid.cell_end(grid.cell_index(ax[e - 1], ay[b], az[a]));
                scan_range(std::max(begin, i + 1), end, p, channel, xi, yi, zi, ri, out);
                d = e;
            }
}
} // namespace

void NeighborList::rebuild(PairList& list, const Particles& p, const CellGrid& grid,
                           const Channel& channel, double skin,
                           const std::vector<std::uint32_t>& previous_index, int threads) {
    // The list before becomes old_, to carry its histories from; the new one is built in
    // old_'s former storage, laid out as the list was.
    if (old_.history_.layout() != list.history_.layout())
        old_.history_ = ContactHistory(list.history_.layout());
    std::swap(old_, list);
    const bool carry = old_.row_start_.size() == p.size() + 1;
    GrainVector<std::uint32_t>& row_start = list.row_start_;
    GrainVector<std::uint32_t>& partner = list.partner_;
    ContactHistory& history = list.history_;
    const GrainVector<std::uint32_t>& old_row_start = old_.row_start_;
    const GrainVector<std::uint32_t>& old_partner = old_.partner_;
    const ContactHistory& old_history = old_.history_;

    const std::size_t n = p.size();
    row_start.assign(n + 1, 0);
    if (local_.size() < static_cast<std::size_t>(threads)) local_.resize(threads);
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        const std::size_t a = n * t / nt, b = n * (t + 1) / nt;
        std::vector<std::uint32_t>& out = local_[t];
        out.clear();
        Stencil stencil;
        for (std::size_t i = a; i < b; ++i) {
            const std::size_t before = out.size();
            build_row(static_cast<std::uint32_t>(i), p, grid, channel, skin, stencil, out);
            row_start[i + 1] = static_cast<std::uint32_t>(out.size() - before);
        }
#pragma omp barrier
#pragma omp single
        {
            for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
            partner.resize(row_start[n]);
            history.resize(row_start[n]);
        }
        std::copy(out.begin(), out.end(), partner.begin() + row_start[a]);
        // Carry the history of pairs that were already listed. A history is that of the
        // row's grain against its partner: a pair whose grains swapped rows (the re-sort put
        // the old partner first) carries it with its components' swap signs.
        for (std::size_t i = a; i < b; ++i) {
            for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
                history.clear(k);
                if (!carry) continue;
                std::uint32_t u = previous_index[i], v = previous_index[partner[k]];
                const bool swapped = u > v;
                if (swapped) std::swap(u, v);
                for (std::uint32_t q = old_row_start[u]; q < old_row_start[u + 1]; ++q) {
                    if (old_partner[q] == v) {
                        history.carry(k, old_history, q, swapped);
                        break;
                    }
                }
            }
        }
    }
}

} // namespace chuteflow::core
