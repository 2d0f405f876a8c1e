#pragma once
// Small engines for physics tests: a few grains in a roomy channel, gravity off unless set.
#include "core/engine.hpp"
#include "core/time_step.hpp"

#include <numbers>

namespace chuteflow::testing {

inline core::ContactMaterial material(double e, double mu, double kn = 2.0e5) {
    return {kn, 2.0 / 7.0, e, mu, 0.0};
}

// The paper's materials, k_n = 2e5, dt = t_c / 50 of the grain-grain contact, no gravity.
inline core::EngineParams paper_params() {
    core::EngineParams p;
    p.channel = {20.0, 20.0, false};
    p.grain_contact = material(0.972, 0.33);
    p.boundary_contact = material(0.8, 0.596);
    p.gravity = {0.0, 0.0, 0.0};
    p.dt = core::shortest_contact_time(p.grain_contact, p.boundary_contact, 1.0, 0.5) /
           core::kAutoStepsPerContact;
    p.threads = 1;
    return p;
}

inline core::Vec3 incline_gravity(double angle_deg) {
    const double t = angle_deg * std::numbers::pi / 180.0;
    return {std::sin(t), 0.0, -std::cos(t)};
}

// Index of the grain with the given stable id (the engine re-orders grains).
inline std::size_t index_of(const core::Particles& p, std::uint32_t id) {
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] == id) return i;
    return p.size();
}

} // namespace chuteflow::testing
