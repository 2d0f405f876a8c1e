#include "core/time_step.hpp"

#include "core/hertz_mindlin.hpp"
#include "core/linear_spring_dashpot.hpp"

#include <algorithm>

namespace chuteflow::core {

double shortest_contact_time(const ContactMaterial& grain, const ContactMaterial& wall,
                             double lightest_mass, double smallest_radius) {
    const auto time = [&](const ContactMaterial& m, double m_eff, double r_eff) {
        if (m.law == ContactLawKind::hertz)
            return HertzMindlin::contact_time(
                HertzMindlin::effective_modulus(m.youngs_modulus, m.poisson_ratio), r_eff, m_eff,
                kHertzImpactSpeed);
        return LinearSpringDashpot::contact_time(m.stiffness, m.restitution, m_eff);
    };
    return std::min(time(grain, 0.5 * lightest_mass, 0.5 * smallest_radius),
                    time(wall, lightest_mass, smallest_radius));
}

} // namespace chuteflow::core
