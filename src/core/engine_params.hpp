#pragma once
// What an engine runs: the channel, the two contact materials, gravity, the time step and
// the neighbour list's skin, the thread count, the overlap bound and a bumpy base's glued
// grains. The engine and the reference stepper take the same parameters.
#include "core/channel.hpp"
#include "core/contact_laws.hpp"
#include "core/glued_bed.hpp"
#include "core/vec3.hpp"

#include <stdexcept>

namespace chuteflow::core {

struct EngineParams {
    Channel channel;
    ContactMaterial grain_contact;    // grain-grain
    ContactMaterial boundary_contact; // grain-base and grain-side wall
    Vec3 gravity{0.0, 0.0, -1.0};     // (sin theta, 0, -cos theta) for the incline
    double dt = 1e-4;
    // Verlet skin (D); the list is rebuilt once a grain moved skin/2 relative to the mean
    // flow. 0: automatic, chosen at each rebuild from how long the last list lasted
    // (core/skin_choice.hpp).
    double skin = 0.1;
    int threads = 1;
    // The run is stopped if an overlap exceeds this fraction of the smaller diameter.
    double overlap_limit = 0.2;
    // A bumpy base's glued grains (none: the flat base alone). The plane z = 0 stays beneath.
    BaseGrains base;
};

// Raised when the state can no longer be trusted (overlap past the bound, NaN, a grain
// through a wall). The message says what happened and what to change.
class SimulationFault : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace chuteflow::core
