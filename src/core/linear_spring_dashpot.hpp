#pragma once
// Linear spring-dashpot normal force with a Cundall-Strack tangential spring: the default
// law and the reference (the paper's, Louge & Keast 2001).
//
// Normal:     F_n = max(0, k_n d + g_n dd/dt),  g_n = 2 zeta sqrt(m_eff k_n),
//             zeta = -ln e / sqrt(pi^2 + ln^2 e)
// so that an unclamped binary collision of effective mass m_eff rebounds with e
// (m_eff = m_i m_j / (m_i + m_j) between grains, m_i against an immovable wall).
// Clamping caveat: the clamp ends the contact when the dashpot would pull, slightly before
// the overlap vanishes, so the actual restitution is a little above e (see
// `clamped_restitution`: 0.97216 for e = 0.972, 0.8081 for e = 0.8).
// Tangential: k_t = tangential_stiffness_ratio k_n, g_t = tangential_damping_ratio g_n (see
// core/contact_law.hpp).
#include "core/contact_law.hpp"
#include "core/contact_load.hpp"

namespace chuteflow::core {

class LinearSpringDashpot {
public:
    static constexpr bool kRolling = false; // WithRolling<...> adds the rolling couple
    static constexpr int kHistory = 3;      // the shear displacement
    static constexpr std::array<double, kHistory> kSwapSign{-1.0, -1.0, -1.0};

    LinearSpringDashpot() = default;
    LinearSpringDashpot(const ContactMaterial& material, double dt);

    // Damping ratio zeta of the normal dashpot for restitution e.
    static double damping_ratio(double restitution);
    // Duration of a binary collision, pi / omega_d (the dashpot's pull included).
    static double contact_time(double stiffness, double restitution, double effective_mass);
    // Restitution and duration of a binary collision once the force is clamped at zero.
    static double clamped_restitution(double restitution);
    static double clamped_contact_time(double stiffness, double restitution, double effective_mass);

    template <class T>
    T normal_damping(T effective_mass) const {
        return damping_factor_ * root(effective_mass);
    }
    const ContactMaterial& material() const { return material_; }

    template <class T>
    ContactLoadT<T> apply(const ContactKinematicsT<T>& c, HistoryT<T, kHistory>& history) const {
        return evaluate<false>(c, history);
    }

    // The load, with the rolling couple if kWithRolling (history: shear, then rolling).
    template <bool kWithRolling, class T, std::size_t K>
    ContactLoadT<T> evaluate(const ContactKinematicsT<T>& c, std::array<T, K>& history) const {
        const Vec3T<T> n = c.normal;
        const T vn = dot(c.relative_velocity, n); // < 0 while approaching
        const Vec3T<T> vt = c.relative_velocity - vn * n;
        const T gamma_n = normal_damping(c.effective_mass);
        T fn = kn_ * c.overlap - gamma_n * vn;
        fn = choose(fn < 0.0, T(0.0), fn);
        return frictional_load<kWithRolling>(c, vt, fn, T(kt_),
                                             material_.tangential_damping_ratio * gamma_n,
                                             material_, dt_, history);
    }

private:
    ContactMaterial material_{};
    double dt_ = 0, kn_ = 0, kt_ = 0, damping_factor_ = 0;
};

} // namespace chuteflow::core
