#pragma once
// Choice and admissibility of the time step, from the shortest binary contact.
#include "core/contact_law.hpp"

#include <cmath>

namespace chuteflow::core {

// The automatic time step resolves the shortest binary contact with this many steps.
inline constexpr double kAutoStepsPerContact = 50.0;
// An explicit time step must resolve it with at least this many (below ~10 the velocity
// Verlet scheme misses the restitution by percents and overlaps overshoot).
inline constexpr double kMinStepsPerContact = 10.0;

// The impact speed (sqrt(gD)) at which a Hertz contact's duration sets the time step: the
// duration shrinks only as v^(-1/5), so a step of t_c(20)/50 still resolves an impact at
// 200 sqrt(gD) with 32 steps. In the paper's flows relative speeds stay well below 20: the
// hottest basal gas has T ~ 20 gD (velocity spread 4.5 sqrt(gD)).
inline constexpr double kHertzImpactSpeed = 20.0;

// Shortest binary contact time: grain-grain pairs of the smallest, lightest grains (m_eff =
// m_min/2, r_eff = r_min/2) and such a grain against a wall (m_eff = m_min, r_eff = r_min);
// for the Hertz law at kHertzImpactSpeed, elastic.
double shortest_contact_time(const ContactMaterial& grain, const ContactMaterial& wall,
                             double lightest_mass, double smallest_radius);

// The largest step not above contact_time / steps_per_contact that divides `period` (the
// sampling interval) into a whole number of steps, so samples fall on whole steps.
inline double automatic_time_step(double contact_time, double period,
                                  double steps_per_contact = kAutoStepsPerContact) {
    return period / std::ceil(period * steps_per_contact / contact_time);
}
inline bool resolves_contact(double dt, double contact_time) {
    return dt > 0.0 && dt <= contact_time / kMinStepsPerContact;
}

} // namespace chuteflow::core
