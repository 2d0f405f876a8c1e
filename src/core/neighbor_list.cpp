#include "core/neighbor_list.hpp"

#include <utility>

namespace chuteflow::core {

void NeighborList::rebuild(const Particles& p, const CellGrid& grid, const Channel& channel,
                           double skin, const std::vector<std::uint32_t>& previous_index) {
    old_row_start_.swap(row_start_);
    old_partner_.swap(partner_);
    old_shear_x_.swap(shear_x_);
    old_shear_y_.swap(shear_y_);
    old_shear_z_.swap(shear_z_);

    const std::size_t n = p.size();
    row_start_.assign(n + 1, 0);
    partner_.clear();
    const auto [nx, ny, nz] = grid.dims();
    std::array<int, 3> ax{}, ay{}, az{};

    for (int cz = 0; cz < nz; ++cz) {
        const int kz = CellGrid::adjacent(cz, nz, false, az);
        for (int cy = 0; cy < ny; ++cy) {
            const int ky = CellGrid::adjacent(cy, ny, channel.periodic_y, ay);
            for (int cx = 0; cx < nx; ++cx) {
                const int kx = CellGrid::adjacent(cx, nx, true, ax);
                const std::size_t c = grid.cell_index(cx, cy, cz);
                for (std::uint32_t i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
                    for (int a = 0; a < kz; ++a)
                        for (int b = 0; b < ky; ++b)
                            for (int d = 0; d < kx; ++d) {
                                const std::size_t nc = grid.cell_index(ax[d], ay[b], az[a]);
                                for (std::uint32_t j = grid.cell_begin(nc); j < grid.cell_end(nc);
                                     ++j) {
                                    if (j <= i) continue;
                                    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
                                    const double dz = p.z[i] - p.z[j];
                                    channel.minimum_image(dx, dy);
                                    const double cut = p.radius[i] + p.radius[j] + skin;
                                    if (dx * dx + dy * dy + dz * dz < cut * cut)
                                        partner_.push_back(j);
                                }
                            }
                    row_start_[i + 1] = static_cast<std::uint32_t>(partner_.size());
                }
            }
        }
    }
    // Cells are visited in index order, and grains are sorted by cell, so rows were filled
    // in grain order: row_start_ is complete. Partners within a row are not sorted; the
    // order is deterministic (a function of positions only).

    const std::size_t pairs = partner_.size();
    shear_x_.assign(pairs, 0.0);
    shear_y_.assign(pairs, 0.0);
    shear_z_.assign(pairs, 0.0);
    if (old_row_start_.size() != n + 1) return; // first build: no history to carry
    for (std::size_t i = 0; i < n; ++i) {
        for (std::uint32_t k = row_start_[i]; k < row_start_[i + 1]; ++k) {
            std::uint32_t a = previous_index[i], b = previous_index[partner_[k]];
            if (a > b) std::swap(a, b);
            for (std::uint32_t q = old_row_start_[a]; q < old_row_start_[a + 1]; ++q) {
                if (old_partner_[q] == b) {
                    shear_x_[k] = old_shear_x_[q];
                    shear_y_[k] = old_shear_y_[q];
                    shear_z_[k] = old_shear_z_[q];
                    break;
                }
            }
        }
    }
}

} // namespace chuteflow::core
