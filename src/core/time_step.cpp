#include "core/time_step.hpp"

#include <algorithm>

namespace chuteflow::core {

double shortest_contact_time(const ContactMaterial& grain, const ContactMaterial& wall,
                             double lightest_mass) {
    const double grain_pair =
        LinearSpringDashpot::contact_time(grain.stiffness, grain.restitution, 0.5 * lightest_mass);
    const double wall_pair =
        LinearSpringDashpot::contact_time(wall.stiffness, wall.restitution, lightest_mass);
    return std::min(grain_pair, wall_pair);
}

} // namespace chuteflow::core
