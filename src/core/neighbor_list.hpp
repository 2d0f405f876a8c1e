#pragma once
// Verlet list of half pairs (j > i) within r_i + r_j + skin, built from a CellGrid, with the
// contact history of each pair (core/contact_history.hpp) stored beside it: the force kernel
// streams both without a hash lookup. At a rebuild the history of pairs that persist is
// carried over.
#include "core/cell_grid.hpp"
#include "core/channel.hpp"
#include "core/contact_history.hpp"
#include "core/particles.hpp"

#include <cstdint>
#include <vector>

namespace chuteflow::core {

class NeighborList {
public:
    // The history's shape (the run's law): before the first rebuild, or with a restore.
    explicit NeighborList(const HistoryLayout& layout = {})
        : history_(layout), old_history_(layout) {}

    // Rebuilds the list for grains already sorted by `grid` (see CellGrid). `previous_index`
    // maps each grain's current index to its index when the list was last built, so that
    // histories follow their pairs through the re-ordering.
    // Rows are built in parallel by `threads` threads; the list does not depend on their
    // number.
    void rebuild(const Particles& p, const CellGrid& grid, const Channel& channel, double skin,
                 const std::vector<std::uint32_t>& previous_index, int threads = 1);

    // Reinstates a saved list (see EngineState); the next rebuild carries its histories.
    void restore(GrainVector<std::uint32_t> row_start, GrainVector<std::uint32_t> partner,
                 ContactHistory history) {
        row_start_ = std::move(row_start);
        partner_ = std::move(partner);
        old_history_ = ContactHistory(history.layout());
        history_ = std::move(history);
    }

    std::size_t pairs() const { return partner_.size(); }
    std::uint32_t row_begin(std::size_t i) const { return row_start_[i]; }
    std::uint32_t row_end(std::size_t i) const { return row_start_[i + 1]; }
    std::uint32_t partner(std::size_t k) const { return partner_[k]; }

    // The pairs' histories (components in the lab frame), pair k at index k.
    ContactHistory& history() { return history_; }
    const ContactHistory& history() const { return history_; }
    const GrainVector<std::uint32_t>& partners() const { return partner_; }
    const GrainVector<std::uint32_t>& row_starts() const { return row_start_; }

private:
    GrainVector<std::uint32_t> row_start_, partner_;
    ContactHistory history_;
    // The previous list, kept to transfer histories.
    GrainVector<std::uint32_t> old_row_start_, old_partner_;
    ContactHistory old_history_;
    std::vector<std::vector<std::uint32_t>> local_; // per-thread rows under construction
};

} // namespace chuteflow::core
