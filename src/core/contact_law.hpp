#pragma once
// What every contact law shares: the contact's kinematics in, the load out, the material it
// is built from, and the tangential part (a Cundall-Strack spring with history).
//
// A law is a small value type chosen once per run (core/contact_laws.hpp): its parameters, the
// size of its per-contact history (kHistory doubles), and
//     ContactLoad apply(const ContactKinematics&, Vec3& history) const
// which the grain-grain and grain-wall loops call for every touching pair. The loops are
// generic over the law (one dispatch per chunk of rows, never a virtual call per contact);
// the law knows nothing of lists, threads or walls.
//
// Tangential (all laws): the shear displacement xi accumulates the tangential slip velocity,
// is kept in the tangent plane as the contact rotates (projected, magnitude preserved), and
// F_t = -k_t xi - g_t v_t is capped at mu F_n; on sliding xi is rescaled so that the spring
// alone carries the Coulomb force. k_t and g_t are the law's (constant for the linear law,
// growing with the overlap for Hertz-Mindlin).
#include "core/vec3.hpp"

#include <cmath>

namespace chuteflow::core {

struct ContactKinematics {
    Vec3 normal;            // unit vector pointing from the partner (grain j or wall) to grain i
    double overlap;         // > 0 while in contact
    Vec3 relative_velocity; // velocity of i's contact point relative to the partner's
    double effective_mass;
    double effective_radius; // r_i r_j / (r_i + r_j); r_i against a flat wall
};

struct ContactLoad {
    Vec3 force;             // on grain i (the partner receives -force)
    Vec3 torque_per_radius; // torque on a body = its radius times this (same sign for i and j)
    double normal_force;    // F_n >= 0
};

enum class ContactModel { linear, hertz };

struct ContactMaterial {
    double stiffness;                  // linear: k_n (mg/D)
    double tangential_stiffness_ratio; // linear: k_t / k_n
    double restitution;                // e in (0, 1]
    double friction;                   // Coulomb mu
    double tangential_damping_ratio;   // g_t / g_n (0: undamped tangential spring)
    ContactModel model = ContactModel::linear;
    double youngs_modulus = 0; // hertz: E (mg/D^2), shared by grains, walls and base
    double poisson_ratio = 0;  // hertz: nu
};

// The tangential force for stiffness kt, damping gamma_t and Coulomb bound fmax, advancing
// the history `shear` by the slip over dt (see the header comment).
inline Vec3 tangential_force(const Vec3& n, const Vec3& vt, double kt, double gamma_t, double fmax,
                             double dt, Vec3& shear) {
    // Keep the shear history in the current tangent plane, with its magnitude.
    const double s2 = norm2(shear);
    if (s2 > 0.0) {
        shear = shear - dot(shear, n) * n;
        const double p2 = norm2(shear);
        if (p2 > 0.0) shear = std::sqrt(s2 / p2) * shear;
    }
    shear += dt * vt;
    Vec3 ft = -kt * shear - gamma_t * vt;
    const double ft2 = norm2(ft);
    if (ft2 > fmax * fmax) {
        ft = (ft2 > 0.0 ? fmax / std::sqrt(ft2) : 0.0) * ft;
        shear = (-1.0 / kt) * (ft + gamma_t * vt);
    }
    return ft;
}

} // namespace chuteflow::core
