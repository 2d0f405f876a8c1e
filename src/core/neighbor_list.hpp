#pragma once
// Verlet list of half pairs (j > i) within r_i + r_j + skin, built from a CellGrid, with the
// tangential shear history of each pair stored beside it: the force kernel streams both
// without a hash lookup. At a rebuild the history of pairs that persist is carried over.
#include "core/cell_grid.hpp"
#include "core/channel.hpp"
#include "core/particles.hpp"

#include <cstdint>
#include <vector>

namespace chuteflow::core {

class NeighborList {
public:
    // Rebuilds the list for grains already sorted by `grid` (see CellGrid). `previous_index`
    // maps each grain's current index to its index when the list was last built, so that
    // shear histories follow their pairs through the re-ordering.
    // Rows are built in parallel by `threads` threads; the list does not depend on their
    // number.
    void rebuild(const Particles& p, const CellGrid& grid, const Channel& channel, double skin,
                 const std::vector<std::uint32_t>& previous_index, int threads = 1);

    // Reinstates a saved list (see EngineState); the next rebuild carries its histories.
    void restore(GrainVector<std::uint32_t> row_start, GrainVector<std::uint32_t> partner,
                 GrainVector<double> shear_x, GrainVector<double> shear_y,
                 GrainVector<double> shear_z) {
        row_start_ = std::move(row_start);
        partner_ = std::move(partner);
        shear_x_ = std::move(shear_x);
        shear_y_ = std::move(shear_y);
        shear_z_ = std::move(shear_z);
    }

    std::size_t pairs() const { return partner_.size(); }
    std::uint32_t row_begin(std::size_t i) const { return row_start_[i]; }
    std::uint32_t row_end(std::size_t i) const { return row_start_[i + 1]; }
    std::uint32_t partner(std::size_t k) const { return partner_[k]; }

    // Shear history of pair k (components in the lab frame).
    double* shear_x() { return shear_x_.data(); }
    double* shear_y() { return shear_y_.data(); }
    double* shear_z() { return shear_z_.data(); }
    const GrainVector<double>& shear_x_values() const { return shear_x_; }
    const GrainVector<double>& shear_y_values() const { return shear_y_; }
    const GrainVector<double>& shear_z_values() const { return shear_z_; }
    const GrainVector<std::uint32_t>& partners() const { return partner_; }
    const GrainVector<std::uint32_t>& row_starts() const { return row_start_; }

private:
    GrainVector<std::uint32_t> row_start_, partner_;
    GrainVector<double> shear_x_, shear_y_, shear_z_;
    // The previous list, kept to transfer histories.
    GrainVector<std::uint32_t> old_row_start_, old_partner_;
    GrainVector<double> old_shear_x_, old_shear_y_, old_shear_z_;
    std::vector<std::vector<std::uint32_t>> local_; // per-thread rows under construction
};

} // namespace chuteflow::core
