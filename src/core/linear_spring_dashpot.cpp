#include "core/linear_spring_dashpot.hpp"

#include <cmath>
#include <numbers>

namespace chuteflow::core {

LinearSpringDashpot::LinearSpringDashpot(const ContactMaterial& material, double dt)
    : material_(material), dt_(dt), kn_(material.stiffness),
      kt_(material.stiffness * material.tangential_stiffness_ratio),
      damping_factor_(2.0 * damping_ratio(material.restitution) * std::sqrt(material.stiffness)) {}

double LinearSpringDashpot::damping_ratio(double e) {
    const double l = std::log(e);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double LinearSpringDashpot::contact_time(double kn, double e, double m_eff) {
    const double zeta = damping_ratio(e);
    const double omega = std::sqrt(kn / m_eff) * std::sqrt(1.0 - zeta * zeta);
    return std::numbers::pi / omega;
}

namespace {
// Phase omega_d * t at which k d + g dd/dt first vanishes (the clamp releases the grains).
// With d(t) = v0/omega_d e^{-beta t} sin(omega_d t) this is tan(phi) = -2 zeta s / (1 - 2 zeta^2),
// s = sqrt(1 - zeta^2), taken in (pi/2, pi].
double release_phase(double zeta) {
    const double s = std::sqrt(1.0 - zeta * zeta);
    return std::numbers::pi - std::atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta);
}
} // namespace

double LinearSpringDashpot::clamped_restitution(double e) {
    const double zeta = damping_ratio(e);
    const double s = std::sqrt(1.0 - zeta * zeta);
    const double phi = release_phase(zeta);
    return -std::exp(-zeta * phi / s) * (std::cos(phi) - zeta / s * std::sin(phi));
}

double LinearSpringDashpot::clamped_contact_time(double kn, double e, double m_eff) {
    const double zeta = damping_ratio(e);
    const double omega = std::sqrt(kn / m_eff) * std::sqrt(1.0 - zeta * zeta);
    return release_phase(zeta) / omega;
}

} // namespace chuteflow::core
