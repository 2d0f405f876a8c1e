#pragma once
// Rolling resistance: a sub-model any law takes on (`WithRolling<Law>`), the elastic-plastic
// spring-dashpot of LAMMPS' `rolling sds` (Luding 2008; the rolling velocity of Wang et al.,
// Particuology 23, 2015, eq. 31).
//
// The contact's rolling velocity is v_r = R* (omega_i - omega_j) x n (n from the partner to
// i). A rolling displacement xi_r accumulates it, kept in the tangent plane as the contact
// turns (magnitude preserved); F_r = -k_r xi_r - g_r v_r is capped at mu_r F_n (xi_r then
// rescaled so that the spring alone carries the cap): the tangential spring's rule, the same
// function (core/contact_law.hpp's tangential_force). The couple on i is R* n x F_r, and minus
// that on the partner: it opposes their relative rolling, at most mu_r R* F_n. A sphere of
// radius r rolling without slip on a flat base (R* = r) thus decelerates at (5/7) mu_r g.
//
// Spring and dashpot are the law's tangential ones at the contact (k_r = k_t, g_r = g_t; for
// Hertz-Mindlin at the current overlap): LAMMPS' sds with k_roll = k_t, gamma_roll = gamma_t.
// The displacement does not change sign when a re-sort swaps the pair's grains (omega_i -
// omega_j and n both flip): its swap sign is +1.
#include "core/contact_law.hpp"

#include <array>
#include <cstddef>

namespace chuteflow::core {

// The rolling displacement's place in a law's history: after the shear displacement.
inline constexpr std::size_t kRollingHistory = kShearHistory;

// The couple on i for spring kr, dashpot gamma_r and cap fmax = mu_r F_n (on the lever R*),
// advancing the rolling displacement in history [kRollingHistory, kRollingHistory + 3).
template <class T, std::size_t K>
inline Vec3T<T> rolling_torque(const ContactKinematicsT<T>& c, T kr, T gamma_r, T fmax, double dt,
                               std::array<T, K>& history) {
    static_assert(K >= kRollingHistory + 3, "the law's history has no rolling displacement");
    const Vec3T<T> vr = c.effective_radius * cross(c.relative_spin, c.normal);
    Vec3T<T> xi = history_vector(history, kRollingHistory);
    const Vec3T<T> fr = tangential_force(c.normal, vr, kr, gamma_r, fmax, dt, xi);
    set_history_vector(history, kRollingHistory, xi);
    return c.effective_radius * cross(c.normal, fr);
}

// Law with the rolling couple: Law's normal and tangential forces (its `evaluate`), then the
// couple above, with the material's rolling_friction.
template <class Law>
class WithRolling : public Law {
public:
    static constexpr bool kRolling = true;
    static constexpr int kHistory = Law::kHistory + 3;
    static constexpr std::array<double, kHistory> kSwapSign = [] {
        std::array<double, kHistory> sign{};
        for (int h = 0; h < Law::kHistory; ++h) sign[h] = Law::kSwapSign[h];
        for (int h = Law::kHistory; h < kHistory; ++h) sign[h] = 1.0;
        return sign;
    }();
    static_assert(Law::kHistory == static_cast<int>(kRollingHistory));

    using Law::Law;

    template <class T>
    ContactLoadT<T> apply(const ContactKinematicsT<T>& c, HistoryT<T, kHistory>& history) const {
        return this->template evaluate<true>(c, history);
    }
};

} // namespace chuteflow::core
