#pragma once
// Verlet list of half pairs (j > i) within r_i + r_j + skin, built from a CellGrid, with the
// contact history of each pair (core/contact_history.hpp) stored beside it: the force kernel
// streams both without a hash lookup. At a rebuild the history of pairs that persist is
// carried over. The list (PairList) is data; NeighborList builds it.
#include "core/cell_grid.hpp"
#include "core/channel.hpp"
#include "core/contact_history.hpp"
#include "core/particles.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace chuteflow::core {

// The list itself: row i holds grain i's partners j > i, pairs [row_begin(i), row_end(i)),
// with each pair's history at its index. A run carries it from step to step (EngineState).
class PairList {
public:
    explicit PairList(const HistoryLayout& layout = {}) : history_(layout) {}
    // A saved list (see EngineState): check it with `fits`.
    PairList(GrainVector<std::uint32_t> row_start, GrainVector<std::uint32_t> partner,
             ContactHistory history)
        : row_start_(std::move(row_start)), partner_(std::move(partner)),
          history_(std::move(history)) {}

    std::size_t pairs() const { return partner_.size(); }
    std::uint32_t row_begin(std::size_t i) const { return row_start_[i]; }
    std::uint32_t row_end(std::size_t i) const { return row_start_[i + 1]; }
    std::uint32_t partner(std::size_t k) const { return partner_[k]; }

    // The pairs' histories (components in the lab frame), pair k at index k.
    ContactHistory& history() { return history_; }
    const ContactHistory& history() const { return history_; }
    const GrainVector<std::uint32_t>& partners() const { return partner_; }
    const GrainVector<std::uint32_t>& row_starts() const { return row_start_; }
    // For a reader of saved lists, which fills them in place.
    GrainVector<std::uint32_t>& partners() { return partner_; }
    GrainVector<std::uint32_t>& row_starts() { return row_start_; }

    // 1 + the largest partner of rows [first, last) (0 for none): the grains they reach.
    std::size_t reach(std::size_t first, std::size_t last) const {
        std::size_t r = 0;
        if (first >= last) return r;
        for (std::uint32_t k = row_begin(first); k < row_end(last - 1); ++k)
            r = std::max<std::size_t>(r, partner_[k] + 1);
        return r;
    }

    // Whether it is a list of n grains whose histories are laid out as `layout`.
    bool fits(std::size_t n, const HistoryLayout& layout) const {
        bool ok = row_start_.size() == n + 1 && history_.layout() == layout &&
                  partner_.size() == history_.size() && row_start_.back() == partner_.size();
        for (std::uint32_t j : partner_) ok = ok && j < n;
        return ok;
    }

private:
    friend class NeighborList;
    GrainVector<std::uint32_t> row_start_, partner_;
    ContactHistory history_;
};

// Builds a PairList (into the one it is given, whose histories are carried over).
class NeighborList {
public:
    // Rebuilds `list` for grains already sorted by `grid` (see CellGrid). `previous_index`
    // maps each grain's current index to its index when the list was last built, so that
    // histories follow their pairs through the re-ordering.
    // Rows are built in parallel by `threads` threads; the list does not depend on their
    // number.
    void rebuild(PairList& list, const Particles& p, const CellGrid& grid, const Channel& channel,
                 double skin, const std::vector<std::uint32_t>& previous_index, int threads = 1);

private:
    PairList old_;                                  // the list before, to transfer histories
    std::vector<std::vector<std::uint32_t>> local_; // per-thread rows under construction
};

} // namespace chuteflow::core
