#pragma once
// Everything the step loop carries from one step to the next, as one struct: the engine holds
// its state as this, and a checkpoint of it (io/checkpoint_file.*) continues the run bitwise
// identically (with the same thread count). What the engine derives from it (cells, thread
// buffers, the boundaries' lookups) is rebuilt from it.
#include "core/boundary_forces.hpp"
#include "core/boundary_history.hpp"
#include "core/neighbor_list.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace chuteflow::core {

struct EngineState {
    std::uint64_t step = 0, rebuilds = 0;
    Particles particles;
    BoundaryHistory boundary_history;
    PairList list;                  // the neighbour list and its pairs' histories
    GrainVector<double> x0, y0, z0; // positions at the last rebuild
    Vec3 mean_displacement;         // of the grains since the last rebuild
    double list_skin = 0;           // the list's skin (0: unknown, rebuilt)
    std::uint64_t built_at = 0;     // the step the list was built at
    BoundaryForces boundary;        // at the last force evaluation
    double max_overlap = 0;         // likewise (fraction of the smaller diameter)
    std::vector<std::size_t> block; // thread t owns rows [block[t], block[t + 1])
};

} // namespace chuteflow::core
