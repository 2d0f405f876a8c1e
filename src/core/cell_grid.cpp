#include "core/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace chuteflow::core {

int CellGrid::adjacent(int c, int n, bool periodic, std::array<int, 3>& out) {
    int count = 0;
    for (int d = -1; d <= 1; ++d) {
        int a = c + d;
        if (periodic) {
            a = (a + n) % n;
        } else if (a < 0 || a >= n) {
            continue;
        }
        if (std::find(out.begin(), out.begin() + count, a) == out.begin() + count) out[count++] = a;
    }
    return count;
}

void CellGrid::bin(const Particles& p, const Channel& channel, double min_cell) {
    const std::size_t n = p.size();
    double zmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) zmax = std::max(zmax, p.z[i]);
    // Counted as doubles, clamped before the cast: a channel 10^12 D long must not overflow.
    const auto cells_along = [min_cell](double extent) {
        return static_cast<int>(std::clamp(std::floor(extent / min_cell), 1.0, 1e9));
    };
    nx_ = cells_along(channel.length);
    ny_ = cells_along(channel.width);
    // At most max(kMinColumns, n) columns: a long or wide channel holding few grains (a
    // dilute gas, a 10^6 D channel) would otherwise get far more cells than grains, and the
    // grid's memory and its counting sort would scale with the channel, not the grains.
    // Columns are widened by halving their count along the axis that has more; the search
    // stays exact (cells only need to be at least min_cell wide), it just visits more
    // grains per cell. Flows of interest have ~10 grains per column and never reach this.
    constexpr std::size_t kMinColumns = 4096;
    const std::size_t max_columns = std::max(kMinColumns, n);
    while (static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) > max_columns) {
        if (nx_ >= ny_)
            nx_ = (nx_ + 1) / 2;
        else
            ny_ = (ny_ + 1) / 2;
    }
    // Layers up to the highest grain, but at most ~8 cells per grain: the top is open, and a
    // grain thrown far above the flow must not make the grid huge. Grains above the last
    // layer share it (a taller top cell: the search stays exact, only their few pairs cost
    // more).
    const double layer_cap =
        std::max(32.0, 8.0 * static_cast<double>(n) / (static_cast<double>(nx_) * ny_));
    nz_ = std::max(1, static_cast<int>(std::min(zmax / min_cell + 1.0, layer_cap)));
    const double sx = nx_ / channel.length, sy = ny_ / channel.width, sz = 1.0 / min_cell;
    // Clamped as doubles: a coordinate far outside the grid must not overflow the cast.
    auto clamp_cell = [](double v, int cells) {
        const double f = std::floor(v);
        return !(f > 0.0) ? 0 : f >= cells - 1 ? cells - 1 : static_cast<int>(f);
    };

    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
    start_.assign(cells + 1, 0);
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t c = cell_index(clamp_cell(p.x[i] * sx, nx_), clamp_cell(p.y[i] * sy, ny_),
                                         clamp_cell(p.z[i] * sz, nz_));
        cell_of_[i] = static_cast<std::uint32_t>(c);
        ++start_[c + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    // Counting sort; stable, so the order is a pure function of the positions.
    order_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    sorted_cell_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sorted_cell_[i] = cell_of_[order_[i]];
}

} // namespace chuteflow::core
