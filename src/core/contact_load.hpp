#pragma once
// What every law does once it has its normal force F_n and its tangential spring (k_t, g_t):
// the tangential force on the shear history (core/contact_law.hpp), the load on grain i and,
// for a law with the rolling couple, the couple on the same spring (core/rolling_resistance.hpp).
#include "core/contact_law.hpp"
#include "core/rolling_resistance.hpp"

#include <array>
#include <cstddef>

namespace chuteflow::core {

// vt: the tangential relative velocity; history: shear displacement, then (kWithRolling) the
// rolling displacement.
template <bool kWithRolling, class T, std::size_t K>
inline ContactLoadT<T> frictional_load(const ContactKinematicsT<T>& c, const Vec3T<T>& vt, T fn,
                                       T kt, T gamma_t, const ContactMaterial& material, double dt,
                                       std::array<T, K>& history) {
    const Vec3T<T> n = c.normal;
    Vec3T<T> shear = history_vector(history, 0);
    const Vec3T<T> ft = tangential_force(n, vt, kt, gamma_t, material.friction * fn, dt, shear);
    set_history_vector(history, 0, shear);
    ContactLoadT<T> load{fn * n + ft, -cross(n, ft), fn};
    if constexpr (kWithRolling)
        load.rolling_torque =
            rolling_torque(c, kt, gamma_t, material.rolling_friction * fn, dt, history);
    return load;
}

} // namespace chuteflow::core
