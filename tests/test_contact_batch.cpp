// The law in lanes (core/contact_batch.hpp) against the same law one contact at a time: every
// output bit equal, for contacts that stick, slide, separate (clamped normal force), have no
// history yet or a history along the normal, and for batches that end in a partial pack; with
// and without the rolling couple.
#include "core/contact_batch.hpp"
#include "core/contact_laws.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

using namespace chuteflow::core;

namespace {

struct Pair {
    Vec3 d;
    double ri, rj, mi, mj;
    Vec3 vi, wi, vj, wj, shear, roll;
};

// Random touching pairs; `kind` cycles through the cases the law branches on.
std::vector<Pair> random_pairs(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.4, 0.6);
    std::vector<Pair> pairs;
    for (std::size_t k = 0; k < n; ++k) {
        Pair p;
        p.ri = radius(rng), p.rj = radius(rng);
        p.mi = p.ri * p.ri * p.ri * 8.0, p.mj = p.rj * p.rj * p.rj * 8.0;
        const Vec3 dir{u(rng), u(rng), u(rng)};
        const double len = norm(dir);
        // Every fifth pair barely touches and separates fast: the dashpot would pull.
        const bool separating = k % 5 == 0;
        const double overlap = separating ? 1e-4 : 0.01 * (1.0 + u(rng)); // else 0-2 %
        const double r = (p.ri + p.rj) * (1.0 - overlap);
        p.d = (r / len) * dir;
        p.vj = Vec3{u(rng), u(rng), u(rng)};
        p.vi = p.vj + Vec3{u(rng), u(rng), u(rng)};
        if (separating) p.vi = p.vi + (50.0 / len) * dir;
        p.wi = Vec3{u(rng), u(rng), u(rng)}, p.wj = Vec3{u(rng), u(rng), u(rng)};
        switch (k % 4) {
        case 0:
            p.shear = p.roll = {};
            break; // a new contact
        case 1:
            p.shear = (1e-3 / len) * dir;
            p.roll = (1e-4 / len) * dir;
            break; // history along the normal
        case 2:
            p.shear = 1e-4 * Vec3{u(rng), u(rng), u(rng)};
            p.roll = 1e-6 * Vec3{u(rng), u(rng), u(rng)};
            break; // sticks
        default:
            p.shear = 0.05 * Vec3{u(rng), u(rng), u(rng)};
            p.roll = 0.05 * Vec3{u(rng), u(rng), u(rng)};
            break; // slides
        }
        pairs.push_back(p);
    }
    return pairs;
}

std::uint64_t bits(double v) {
    return std::bit_cast<std::uint64_t>(v);
}

struct Cases {
    int sliding = 0, clamped = 0, rolling_capped = 0;
};

// Pair p's history for law Law: the shear displacement, then the rolling one.
template <class Law>
LawHistory<Law> history_of(const Pair& p) {
    LawHistory<Law> h{};
    set_history_vector(h, 0, p.shear);
    if constexpr (Law::kRolling) set_history_vector(h, kRollingHistory, p.roll);
    return h;
}

// Checks the batch of n pairs; counts the cases met into `cases`.
template <class Law>
void expect_lanes_equal_scalar(const Law& law, std::size_t n, Cases& cases) {
    using B = ContactBatch;
    constexpr std::size_t w = B::kWidth;
    const std::vector<Pair> pairs = random_pairs(n, 42 + n);
    ContactBatch batch;
    batch.reset<Law>(n, 1);
    for (std::size_t e = 0; e < n; ++e) {
        const Pair& p = pairs[e];
        double* c = batch.at<Law>(e);
        const double in[] = {p.d.x,  p.d.y,  p.d.z,  norm2(p.d), p.ri,   p.rj,   p.mi,
                             p.mj,   p.vi.x, p.vi.y, p.vi.z,     p.wi.x, p.wi.y, p.wi.z,
                             p.vj.x, p.vj.y, p.vj.z, p.wj.x,     p.wj.y, p.wj.z};
        for (int f = 0; f < B::fx; ++f) c[f * w] = in[f];
        const LawHistory<Law> h = history_of<Law>(p);
        for (int k = 0; k < Law::kHistory; ++k) c[(B::kHistoryField + k) * w] = h[k];
    }
    batch.end_row(n);
    const double largest = batch.evaluate(law);

    double expected_largest = 0.0;
    int slid = 0, clamped = 0, capped = 0;
    for (std::size_t e = 0; e < n; ++e) {
        const Pair& p = pairs[e];
        LawHistory<Law> history = history_of<Law>(p);
        const double r = std::sqrt(norm2(p.d));
        const ContactLoad load =
            grain_pair_load(law, p.d, r, p.ri, p.rj, p.vi, p.wi, p.vj, p.wj, p.mi, p.mj, history);
        expected_largest =
            std::max(expected_largest, (p.ri + p.rj - r) / (2.0 * std::min(p.ri, p.rj)));
        const double* c = batch.at<Law>(e);
        std::vector<double> want = {load.force.x,
                                    load.force.y,
                                    load.force.z,
                                    load.torque_per_radius.x,
                                    load.torque_per_radius.y,
                                    load.torque_per_radius.z};
        want.insert(want.end(), history.begin(), history.end());
        if constexpr (Law::kRolling) {
            for (double v : {load.rolling_torque.x, load.rolling_torque.y, load.rolling_torque.z})
                want.push_back(v);
            // The couple at its cap mu_r R* F_n (R* = r_i r_j / (r_i + r_j)).
            const double cap =
                law.material().rolling_friction * p.ri * p.rj / (p.ri + p.rj) * load.normal_force;
            capped += cap > 0 && norm(load.rolling_torque) >= 0.999999 * cap;
        }
        ASSERT_EQ(want.size(), static_cast<std::size_t>(B::Layout<Law>::kFields - B::fx));
        for (int f = B::fx; f < B::Layout<Law>::kFields; ++f)
            ASSERT_EQ(bits(c[f * w]), bits(want[f - B::fx])) << "contact " << e << " field " << f;
        const Vec3 ft = load.force - load.normal_force * (1.0 / r) * p.d;
        slid += norm2(ft) > 0 &&
                norm2(ft) >= 0.999999 * (0.33 * load.normal_force) * (0.33 * load.normal_force);
        clamped += load.normal_force == 0.0;
    }
    EXPECT_EQ(bits(largest), bits(expected_largest));
    cases.sliding += slid;
    cases.clamped += clamped;
    cases.rolling_capped += capped;
    std::printf("%zu contacts in packs of %zu: %d sliding, %d with the normal force clamped\n", n,
                w, slid, clamped);
}

ContactMaterial material(ContactLawKind model, double rolling_friction = 0.0) {
    ContactMaterial m{2e5, 2.0 / 7.0, 0.972, 0.33, 0.0};
    m.rolling_friction = rolling_friction;
    m.law = model;
    m.youngs_modulus = 1e7;
    m.poisson_ratio = 0.3;
    return m;
}

} // namespace

TEST(ContactBatch, LinearLawInLanesIsBitwiseTheScalarLaw) {
    const LinearSpringDashpot law(material(ContactLawKind::linear), 1e-4);
    Cases cases;
    for (std::size_t n : {1u, 7u, 64u, 203u}) expect_lanes_equal_scalar(law, n, cases);
    // The cases the law branches on were met.
    EXPECT_GT(cases.sliding, 10);
    EXPECT_GT(cases.clamped, 10);
}

TEST(ContactBatch, HertzLawInLanesIsBitwiseTheScalarLaw) {
    const HertzMindlin law(material(ContactLawKind::hertz), 6e-5);
    Cases cases;
    for (std::size_t n : {3u, 64u, 203u}) expect_lanes_equal_scalar(law, n, cases);
    EXPECT_GT(cases.sliding, 10);
    EXPECT_GT(cases.clamped, 10);
}

TEST(ContactBatch, LawsWithTheRollingCoupleInLanesAreBitwiseTheScalarLaws) {
    Cases cases;
    const WithRolling<LinearSpringDashpot> linear(material(ContactLawKind::linear, 0.1), 1e-4);
    for (std::size_t n : {5u, 64u, 203u}) expect_lanes_equal_scalar(linear, n, cases);
    const WithRolling<HertzMindlin> hertz(material(ContactLawKind::hertz, 0.1), 6e-5);
    for (std::size_t n : {5u, 203u}) expect_lanes_equal_scalar(hertz, n, cases);
    EXPECT_GT(cases.sliding, 10);
    EXPECT_GT(cases.clamped, 10);
    EXPECT_GT(cases.rolling_capped, 10); // the couple's cap was met too
}
