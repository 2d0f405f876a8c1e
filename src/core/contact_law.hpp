#pragma once
// Linear spring-dashpot normal force with a Cundall-Strack tangential spring.
//
// The law is self-contained: kinematics of one contact and its shear history in,
// force and torque out. The step loop never looks inside, so a Hertz-Mindlin law can sit
// beside this one behind the same `apply` signature.
//
// Normal:     F_n = max(0, k_n d + g_n dd/dt),  g_n = 2 zeta sqrt(m_eff k_n),
//             zeta = -ln e / sqrt(pi^2 + ln^2 e)
// so that an unclamped binary collision of effective mass m_eff rebounds with e
// (m_eff = m_i m_j / (m_i + m_j) between grains, m_i against an immovable wall).
// Clamping caveat: the clamp ends the contact when the dashpot would pull, slightly before
// the overlap vanishes, so the actual restitution is a little above e (see
// `clamped_restitution`: 0.97216 for e = 0.972, 0.8081 for e = 0.8).
//
// Tangential: the shear displacement xi accumulates the tangential slip velocity, is kept
// in the tangent plane as the contact rotates (projected, magnitude preserved), and
// F_t = -k_t xi - g_t v_t is capped at mu F_n; on sliding xi is rescaled so that the
// spring alone carries the Coulomb force.
#include "core/vec3.hpp"

namespace chuteflow::core {

struct ContactKinematics {
    Vec3 normal;            // unit vector pointing from the partner (grain j or wall) to grain i
    double overlap;         // > 0 while in contact
    Vec3 relative_velocity; // velocity of i's contact point relative to the partner's
    double effective_mass;
};

struct ContactLoad {
    Vec3 force;             // on grain i (the partner receives -force)
    Vec3 torque_per_radius; // torque on a body = its radius times this (same sign for i and j)
    double normal_force;    // F_n >= 0
};

struct ContactMaterial {
    double stiffness;                  // k_n (mg/D)
    double tangential_stiffness_ratio; // k_t / k_n
    double restitution;                // e in (0, 1]
    double friction;                   // Coulomb mu
    double tangential_damping_ratio;   // g_t / g_n (0: undamped tangential spring)
};

class LinearSpringDashpot {
public:
    LinearSpringDashpot() = default;
    LinearSpringDashpot(const ContactMaterial& material, double dt);

    // Damping ratio zeta of the normal dashpot for restitution e.
    static double damping_ratio(double restitution);
    // Duration of a binary collision, pi / omega_d (the dashpot's pull included).
    static double contact_time(double stiffness, double restitution, double effective_mass);
    // Restitution and duration of a binary collision once the force is clamped at zero.
    static double clamped_restitution(double restitution);
    static double clamped_contact_time(double stiffness, double restitution, double effective_mass);

    double normal_damping(double effective_mass) const {
        return damping_factor_ * std::sqrt(effective_mass);
    }
    const ContactMaterial& material() const { return material_; }

    ContactLoad apply(const ContactKinematics& c, Vec3& shear) const {
        const Vec3 n = c.normal;
        const double vn = dot(c.relative_velocity, n); // < 0 while approaching
        const Vec3 vt = c.relative_velocity - vn * n;
        const double gamma_n = normal_damping(c.effective_mass);
        double fn = kn_ * c.overlap - gamma_n * vn;
        if (fn < 0.0) fn = 0.0;

        // Keep the shear history in the current tangent plane, with its magnitude.
        const double s2 = norm2(shear);
        if (s2 > 0.0) {
            shear = shear - dot(shear, n) * n;
            const double p2 = norm2(shear);
            if (p2 > 0.0) shear = std::sqrt(s2 / p2) * shear;
        }
        shear += dt_ * vt;

        const double gamma_t = material_.tangential_damping_ratio * gamma_n;
        Vec3 ft = -kt_ * shear - gamma_t * vt;
        const double ft2 = norm2(ft);
        const double fmax = material_.friction * fn;
        if (ft2 > fmax * fmax) {
            ft = (ft2 > 0.0 ? fmax / std::sqrt(ft2) : 0.0) * ft;
            shear = (-1.0 / kt_) * (ft + gamma_t * vt);
        }
        return {fn * n + ft, -cross(n, ft), fn};
    }

private:
    ContactMaterial material_{};
    double dt_ = 0, kn_ = 0, kt_ = 0, damping_factor_ = 0;
};

} // namespace chuteflow::core
