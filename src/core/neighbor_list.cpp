#include "core/neighbor_list.hpp"

#include <omp.h>

#include <utility>

namespace chuteflow::core {

namespace {
// Appends grain i's partners j > i to `out`, visiting adjacent cells in a fixed order, so
// that a row does not depend on how the rows were shared among threads.
void build_row(std::uint32_t i, const Particles& p, const CellGrid& grid, const Channel& channel,
               double skin, std::vector<std::uint32_t>& out) {
    const auto [nx, ny, nz] = grid.dims();
    const auto [cx, cy, cz] = grid.cell_coordinates(grid.sorted_cell(i));
    std::array<int, 3> ax{}, ay{}, az{};
    const int kx = CellGrid::adjacent(cx, nx, true, ax);
    const int ky = CellGrid::adjacent(cy, ny, channel.periodic_y, ay);
    const int kz = CellGrid::adjacent(cz, nz, false, az);
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i] + skin;
    for (int a = 0; a < kz; ++a)
        for (int b = 0; b < ky; ++b)
            for (int d = 0; d < kx; ++d) {
                const std::size_t c = grid.cell_index(ax[d], ay[b], az[a]);
                const std::uint32_t end = grid.cell_end(c);
                for (std::uint32_t j = std::max(grid.cell_begin(c), i + 1); j < end; ++j) {
                    double dx = xi - p.x[j], dy = yi - p.y[j];
                    const double dz = zi - p.z[j];
                    channel.minimum_image(dx, dy);
                    const double cut = ri + p.radius[j];
                    if (dx * dx + dy * dy + dz * dz < cut * cut) out.push_back(j);
                }
            }
}
} // namespace

void NeighborList::rebuild(PairList& list, const Particles& p, const CellGrid& grid,
                           const Channel& channel, double skin,
                           const std::vector<std::uint32_t>& previous_index, int threads) {
    old_.row_start_.swap(list.row_start_);
    old_.partner_.swap(list.partner_);
    if (old_.history_.layout() != list.history_.layout())
        old_.history_ = ContactHistory(list.history_.layout());
    old_.history_.swap(list.history_);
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
        for (std::size_t i = a; i < b; ++i) {
            const std::size_t before = out.size();
            build_row(static_cast<std::uint32_t>(i), p, grid, channel, skin, out);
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
