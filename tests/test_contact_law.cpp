// Unit tests of the contact law alone: forces for prescribed kinematics.
#include "core/linear_spring_dashpot.hpp"
#include "core/rolling_resistance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace chuteflow::core;

namespace {
const ContactMaterial kMat{1000.0, 0.5, 0.9, 0.4, 0.0};
constexpr double kDt = 1e-4;
using History = LawHistory<LinearSpringDashpot>;
} // namespace

TEST(ContactLaw, StaticOverlapGivesSpringForceAlongNormal) {
    LinearSpringDashpot law(kMat, kDt);
    History shear{};
    const ContactLoad c = law.apply({{0, 0, 1}, 0.01, {0, 0, 0}, 0.5, 0.25, {}}, shear);
    EXPECT_DOUBLE_EQ(c.normal_force, 10.0);
    EXPECT_DOUBLE_EQ(c.force.z, 10.0);
    EXPECT_EQ(c.force.x, 0.0);
    EXPECT_EQ(c.torque_per_radius.x, 0.0);
}

TEST(ContactLaw, DampingOpposesApproachAndForceIsNeverAttractive) {
    LinearSpringDashpot law(kMat, kDt);
    History shear{};
    const double gamma = law.normal_damping(0.5);
    const ContactLoad approaching = law.apply({{0, 0, 1}, 0.01, {0, 0, -1}, 0.5, 0.25, {}}, shear);
    EXPECT_NEAR(approaching.normal_force, 10.0 + gamma, 1e-12);
    // Separating fast: the dashpot would pull; the force is clamped at zero.
    const ContactLoad separating = law.apply({{0, 0, 1}, 1e-4, {0, 0, 10}, 0.5, 0.25, {}}, shear);
    EXPECT_EQ(separating.normal_force, 0.0);
}

TEST(ContactLaw, DampingRatioReproducesRestitutionOfTheUnclampedOscillator) {
    for (double e : {0.3, 0.8, 0.972}) {
        const double zeta = LinearSpringDashpot::damping_ratio(e);
        // e = exp(-zeta pi / sqrt(1 - zeta^2)) for the damped harmonic oscillator.
        EXPECT_NEAR(std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta)), e, 1e-14);
    }
    EXPECT_EQ(LinearSpringDashpot::damping_ratio(1.0), 0.0);
    EXPECT_NEAR(LinearSpringDashpot::clamped_restitution(1.0), 1.0, 1e-15);
    // The clamp releases the grains early: restitution above nominal, contact shorter.
    EXPECT_GT(LinearSpringDashpot::clamped_restitution(0.8), 0.8);
    EXPECT_LT(LinearSpringDashpot::clamped_contact_time(1000, 0.8, 0.5),
              LinearSpringDashpot::contact_time(1000, 0.8, 0.5));
}

// The clamped oscillator integrated independently (RK4, 10^-6 of its period's scale): unit
// effective mass and stiffness, the damping of restitution e, released where the force
// k d + gamma v first reaches zero. Its exit speed over its entry speed is the clamped
// restitution: 0.97216 for e = 0.972 and 0.80810 for 0.8 (the literature's values for the
// linear spring-dashpot with a non-negative normal force).
namespace {
double integrated_clamped_restitution(double e) {
    const double zeta = LinearSpringDashpot::damping_ratio(e), gamma = 2.0 * zeta;
    const auto a = [gamma](double d, double v) { return -d - gamma * v; };
    double d = 0.0, v = 1.0;
    const double h = 1e-6;
    for (double t = 0.0; t < 10.0; t += h) {
        const double k1d = v, k1v = a(d, v);
        const double k2d = v + 0.5 * h * k1v, k2v = a(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
        const double k3d = v + 0.5 * h * k2v, k3v = a(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
        const double k4d = v + h * k3v, k4v = a(d + h * k3d, v + h * k3v);
        d += h * (k1d + 2 * k2d + 2 * k3d + k4d) / 6.0;
        v += h * (k1v + 2 * k2v + 2 * k3v + k4v) / 6.0;
        if (t > 0.1 && d + gamma * v <= 0.0) return -v;
    }
    return NAN;
}
} // namespace

TEST(ContactLaw, ClampedRestitutionIsTheIndependentlyIntegratedOne) {
    EXPECT_NEAR(integrated_clamped_restitution(0.972), 0.97216, 1e-5);
    EXPECT_NEAR(integrated_clamped_restitution(0.8), 0.80810, 1e-5);
    for (double e : {0.3, 0.8, 0.972})
        EXPECT_NEAR(LinearSpringDashpot::clamped_restitution(e), integrated_clamped_restitution(e),
                    1e-5)
            << e;
}

TEST(ContactLaw, TangentialSpringAccumulatesSlipAndIsCappedByCoulomb) {
    LinearSpringDashpot law(kMat, kDt);
    History shear{};
    const Vec3 n{0, 0, 1};
    // Slow slip: the spring stretches by v dt each call, force -k_t xi.
    ContactLoad c{};
    for (int k = 0; k < 10; ++k) c = law.apply({n, 0.01, {0.1, 0, 0}, 0.5, 0.25, {}}, shear);
    EXPECT_NEAR(shear[0], 10 * kDt * 0.1, 1e-15);
    EXPECT_NEAR(c.force.x, -500.0 * shear[0], 1e-12);
    // Torque on a body below the contact (normal +z): -n x F_t, i.e. +y for F_t along -x.
    EXPECT_GT(c.torque_per_radius.y, 0.0);
    // Fast slip: the force saturates at mu F_n and the spring is rescaled to carry it.
    for (int k = 0; k < 1000; ++k) c = law.apply({n, 0.01, {1.0, 0, 0}, 0.5, 0.25, {}}, shear);
    EXPECT_NEAR(c.force.x, -0.4 * 10.0, 1e-12);
    EXPECT_NEAR(500.0 * shear[0], 0.4 * 10.0, 1e-12);
}

TEST(ContactLaw, ShearHistoryIsKeptInTheTangentPlaneWithItsMagnitude) {
    LinearSpringDashpot law(kMat, kDt);
    History shear{1e-3, 0, 0};
    // The contact normal has rotated by 30 degrees about y.
    const double a = std::numbers::pi / 6;
    const Vec3 n{std::sin(a), 0, std::cos(a)};
    law.apply({n, 0.01, {0, 0, 0}, 0.5, 0.25, {}}, shear);
    EXPECT_NEAR(dot(history_vector(shear, 0), n), 0.0, 1e-18);
    EXPECT_NEAR(norm(history_vector(shear, 0)), 1e-3, 1e-15);
}

// The rolling couple (core/rolling_resistance.hpp) for prescribed kinematics: a contact below
// grain i (normal +z, R* = 0.25, F_n = 10) whose grain spins about +y relative to its partner
// (rolling towards +x). The spring is the tangential one (k_t = 500), so the rolling
// displacement grows by R* omega dt per call and the couple -R* k_t xi_r (about -y) opposes the
// spin, until it reaches mu_r R* F_n and stays there.
TEST(ContactLaw, RollingCoupleOpposesTheRelativeRollingAndIsCappedAtMuRRFn) {
    ContactMaterial m = kMat;
    m.rolling_friction = 0.1;
    const WithRolling<LinearSpringDashpot> law(m, kDt);
    LawHistory<WithRolling<LinearSpringDashpot>> h{};
    const Vec3 n{0, 0, 1}, spin{0, 2.0, 0};
    const ContactKinematics c{n, 0.01, {}, 0.5, 0.25, spin};
    ContactLoad load{};
    for (int k = 0; k < 10; ++k) load = law.apply(c, h);
    const double xi = 10 * kDt * 0.25 * 2.0; // R* omega t, along +x
    EXPECT_NEAR(h[kRollingHistory], xi, 1e-15);
    EXPECT_NEAR(load.rolling_torque.y, -0.25 * 500.0 * xi, 1e-12);
    EXPECT_EQ(load.rolling_torque.x, 0.0);
    EXPECT_EQ(load.rolling_torque.z, 0.0);
    // No slip at the contact point: the tangential force and its torque stay zero.
    EXPECT_EQ(load.force.x, 0.0);
    EXPECT_EQ(load.torque_per_radius.y, 0.0);
    for (int k = 0; k < 10000; ++k) load = law.apply(c, h);
    EXPECT_NEAR(load.rolling_torque.y, -0.1 * 0.25 * 10.0, 1e-12);
    EXPECT_NEAR(500.0 * h[kRollingHistory], 0.1 * 10.0, 1e-12); // the spring carries the cap
}

// A pair seen from either grain: the normal and the relative spin flip, so the rolling velocity
// does not, and the couple on the other grain is minus this one's. Hence the rolling history's
// swap sign +1, the shear's -1 (core/contact_history.hpp).
TEST(ContactLaw, RollingHistoryIsTheSameSeenFromEitherGrain) {
    ContactMaterial m = kMat;
    m.rolling_friction = 0.3;
    using Law = WithRolling<LinearSpringDashpot>;
    const Law law(m, kDt);
    const Vec3 n = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};
    const Vec3 vrel{0.2, -0.1, 0.05}, spin{0.3, -0.7, 1.1};
    LawHistory<Law> from_i{}, from_j{};
    ContactLoad on_i{}, on_j{};
    for (int k = 0; k < 50; ++k) {
        on_i = law.apply({n, 0.01, vrel, 0.5, 0.25, spin}, from_i);
        on_j = law.apply({-1.0 * n, 0.01, -1.0 * vrel, 0.5, 0.25, -1.0 * spin}, from_j);
    }
    for (int h = 0; h < Law::kHistory; ++h)
        EXPECT_DOUBLE_EQ(from_j[h], Law::kSwapSign[h] * from_i[h]) << "component " << h;
    EXPECT_EQ(Law::kSwapSign[0], -1.0);
    EXPECT_EQ(Law::kSwapSign[kRollingHistory], 1.0);
    const Vec3 sum = on_i.rolling_torque + on_j.rolling_torque;
    EXPECT_NEAR(norm(sum), 0.0, 1e-15);
    EXPECT_GT(norm(on_i.rolling_torque), 0.0);
}
