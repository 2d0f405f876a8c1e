#pragma once
// The interactions of a step: the grain-grain contacts of a range of the list's rows and each
// row's grain's boundary contacts, their loads added where each reaction goes. The schedules
// (core/single_step_schedule.*, core/multi_front_schedule.*) decide which rows are computed
// when, by which thread, and what is done with the grains between; this computes them, the
// same way for every schedule. The physics of each contact is core/contact_kinematics.hpp's
// and the law's.
#include "core/boundaries.hpp"
#include "core/boundary_forces.hpp"
#include "core/channel.hpp"
#include "core/contact_batch.hpp"
#include "core/contact_laws.hpp"
#include "core/engine_params.hpp"
#include "core/engine_state.hpp"
#include "core/observer.hpp"

#include <cstddef>
#include <vector>

namespace chuteflow::core {

// What one thread accumulates besides its own block's loads: those on the grains
// [first, first + fx.size()) past its block that its rows reach (an interface one cell slab
// thick), its share of the boundary forces and of the overlap bound, and its contacts on a
// step that records them.
struct alignas(64) ThreadLoads { // a line of its own: threads update theirs side by side
    std::size_t first = 0;
    std::vector<double> fx, fy, fz, tx, ty, tz;
    BoundaryForces boundary;
    double max_overlap = 0.0;
    ContactBatch batch;                 // the closed contacts of the rows in progress
    std::vector<ContactForce> contacts; // recorded ones, in row order
};

class ContactPass {
public:
    // `max_radius`: the flow's largest grain. Throws std::invalid_argument for an
    // inconsistent bumpy base.
    ContactPass(const EngineParams& params, double max_radius);

    const ContactLaws& laws() const { return laws_; }
    const Boundaries& boundaries() const { return boundaries_; }

    // Rows [first, last) of the state's list, each row followed by its grain's boundary
    // contacts (the grain's loads are complete for this pass once its row is done: a half
    // list's later rows never reach it, so the boundaries add theirs in the order a separate
    // pass would, while the grain's data are in cache). The loads on grains below `end` go to
    // the particles, those past it to `l`'s interface; with `record`, every contact to
    // l.contacts. The histories are updated in place.
    void rows(EngineState& s, std::size_t first, std::size_t last, std::size_t end, ThreadLoads& l,
              bool record) const;

private:
    // In three passes: gather the touching pairs, the law in lanes on the batch, add the
    // loads where each reaction goes.
    template <class Law>
    void rows(const LawPair<Law>& laws, EngineState& s, std::size_t first, std::size_t last,
              std::size_t end, ThreadLoads& l, bool record) const;
    template <class Law>
    void gather(EngineState& s, std::size_t first, std::size_t last, ContactBatch& batch) const;
    template <class Law>
    void add_loads(const Law& boundary_law, EngineState& s, std::size_t first, std::size_t last,
                   std::size_t end, ThreadLoads& l, bool record) const;

    Channel channel_;
    ContactLaws laws_; // chosen once (the params' materials)
    Boundaries boundaries_;
};

} // namespace chuteflow::core
