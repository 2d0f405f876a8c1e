// The stress fields against identities they must satisfy whatever the flow: the engine's
// recorded contacts are every force on each grain; the bins' stresses sum to the contacts'
// virial; across every horizontal plane the contact part carries exactly what Newton's law of
// the grains above it says; the kinetic part is the bins' velocity covariance; the rheology
// read off a known field is that field's.
#include "analysis/rheology.hpp"
#include "core/engine.hpp"
#include "fixtures.hpp"
#include "io/run_files.hpp"
#include "measure/field_accumulator.hpp"
#include "setup/glued_monolayer.hpp"
#include "setup/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <vector>

using namespace chuteflow;

namespace {

// A loose pile of grains of diameters 0.9-1.1 just above the base of a narrow channel on a
// 25 degree incline, walled or periodic across, on a flat or bumpy base (probe_after lets it
// fall and settle into lasting contacts: 3 time units, while it still creeps).
struct Pile {
    core::EngineParams params;
    core::Particles grains;
};

Pile pile(bool periodic_y, bool bumpy, std::uint64_t seed) {
    Pile pl;
    pl.params = chuteflow::testing::paper_params();
    // Dissipative contacts, so that the pile is soon a pile (lasting contacts, walls pressed).
    pl.params.grain_contact = chuteflow::testing::material(0.3, 0.5);
    pl.params.boundary_contact = chuteflow::testing::material(0.3, 0.6);
    pl.params.channel = {7.0, 6.0, periodic_y};
    pl.params.gravity = chuteflow::testing::incline_gravity(25.0);
    if (bumpy) pl.params.base = setup::random_monolayer(pl.params.channel, 1.0, seed);
    setup::Random rng(seed);
    const double floor = bumpy ? 1.6 : 0.56;
    for (int iz = 0; iz < 5; ++iz)
        for (int iy = 0; iy < 5; ++iy)
            for (int ix = 0; ix < 6; ++ix)
                pl.grains.add(0.6 + 1.1 * ix, 0.6 + 1.15 * iy + 0.05 * rng.uniform(),
                              floor + 1.06 * iz, 0.3 * rng.uniform(), 0.2 * rng.uniform(),
                              -0.3 * rng.uniform(), 0, 0, 0, 0.9 + 0.2 * rng.uniform());
    return pl;
}

// Reads the contacts (and the grains) of one step.
class ContactProbe : public core::Observer {
public:
    explicit ContactProbe(std::uint64_t step) : step_(step) {}
    bool reads_grains(std::uint64_t s) const override { return s == step_; }
    bool reads_contacts(std::uint64_t s) const override { return s == step_; }
    void on_step(const core::StepView& v) override {
        if (v.step != step_) return;
        ASSERT_NE(v.contacts, nullptr);
        contacts = *v.contacts;
        grains = v.particles;
        gravity = v.gravity;
    }
    std::vector<core::ContactForce> contacts;
    core::Particles grains;
    core::Vec3 gravity;

private:
    std::uint64_t step_;
};

// The engine after `steps` steps with a probe of the last.
struct Probed {
    core::EngineParams params;
    ContactProbe probe{0};
    core::BoundaryForces boundary;
};

Probed probe_after(const Pile& pl, std::uint64_t steps) {
    Probed r{pl.params, ContactProbe(steps), {}};
    core::Engine engine(pl.params, pl.grains);
    core::Observer* observers[] = {&r.probe};
    engine.advance(steps, observers);
    r.boundary = engine.boundary_forces();
    return r;
}

double largest_force(const core::Particles& p) {
    double f = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        f = std::max({f, std::abs(p.fx[i]), std::abs(p.fy[i]), std::abs(p.fz[i])});
    return f;
}

// -f_a l_b of a contact, in the stress components' order.
std::array<double, analysis::kStressComponents> virial(const core::ContactForce& c) {
    const core::Vec3 f = c.force, l = c.branch;
    return {-f.x * l.x, -f.y * l.y, -f.z * l.z, -f.x * l.y, -f.x * l.z,
            -f.y * l.z, -f.y * l.x, -f.z * l.x, -f.z * l.y};
}

// The contacts' part of a map's stress component k in bin b.
double contact_part(const analysis::BinAverages& a, std::size_t k, std::size_t b) {
    return a.stress[k][b] - a.stress_kinetic[analysis::kinetic_component(k)][b];
}

} // namespace

// Each grain's recorded contact forces (its own, and the reactions of those recorded on its
// partners) plus its weight are the force the engine integrates, on a flat and a bumpy base,
// with walls or a periodic width, on one thread and two. A contact left out, or recorded
// twice, shows as a whole contact force (~1 mg) on some grain.
TEST(Stress, RecordedContactsAreEveryForceOnEachGrain) {
    for (bool bumpy : {false, true})
        for (bool periodic : {false, true}) {
            const int threads = bumpy == periodic ? 2 : 1;
            {
                Pile pl = pile(periodic, bumpy, 7);
                pl.params.threads = threads;
                const Probed r = probe_after(pl, 30000);
                const core::Particles& p = r.probe.grains;
                std::vector<core::Vec3> sum(p.size());
                for (std::size_t i = 0; i < p.size(); ++i) sum[i] = p.mass[i] * r.probe.gravity;
                std::size_t pairs = 0, walls = 0, base = 0;
                for (const core::ContactForce& c : r.probe.contacts) {
                    sum[c.i] += c.force;
                    if (!c.on_boundary()) {
                        sum[c.j] += -c.force;
                        ++pairs;
                    } else {
                        ++(c.j == core::ContactForce::kBase ? base : walls);
                    }
                }
                const std::string label = "bumpy " + std::to_string(bumpy) + " periodic " +
                                          std::to_string(periodic) + " threads " +
                                          std::to_string(threads);
                EXPECT_GT(pairs, 20u) << label; // a pile in contact
                EXPECT_GT(base, 5u) << label;
                EXPECT_EQ(walls == 0, periodic) << label;
                const double tolerance = 1e-11 * largest_force(p);
                for (std::size_t i = 0; i < p.size(); ++i) {
                    EXPECT_NEAR(sum[i].x, p.fx[i], tolerance) << label << " grain " << i;
                    EXPECT_NEAR(sum[i].y, p.fy[i], tolerance) << label << " grain " << i;
                    EXPECT_NEAR(sum[i].z, p.fz[i], tolerance) << label << " grain " << i;
                }
            }
        }
}

// Steps without a reader of the contacts record none, and recording them leaves the trajectory
// bitwise as it was.
TEST(Stress, RecordingTheContactsDoesNotChangeTheTrajectory) {
    const Pile pl = pile(false, false, 3);
    core::Engine plain(pl.params, pl.grains), probed(pl.params, pl.grains);
    ContactProbe probe(6000);
    core::Observer* observers[] = {&probe};
    plain.advance(8000);
    probed.advance(8000, observers);
    EXPECT_FALSE(probe.contacts.empty());
    EXPECT_EQ(probed.view().contacts, nullptr); // step 8000 was not recorded
    for (std::size_t i = 0; i < plain.particles().size(); ++i) {
        EXPECT_EQ(plain.particles().x[i], probed.particles().x[i]);
        EXPECT_EQ(plain.particles().vz[i], probed.particles().vz[i]);
    }
}

// Summed over the bins, stress times the bin's volume is the contacts' virial sum
// -sum f_a l_b (all nine components, periodic seams crossed) plus the kinetic part, to
// rounding; the centre profile (whose band is the whole of this narrow channel) too. And the
// wall profile sums to the walls' load of that state.
TEST(Stress, BinsSumToTheVirialOfTheContacts) {
    for (bool periodic : {false, true}) {
        const Pile pl = pile(periodic, true, 11);
        const Probed r = probe_after(pl, 30000);
        const core::Particles& p = r.probe.grains;
        for (double bin : {1.0, 0.3}) {
            measure::FieldAccumulator f(pl.params.channel, bin, 1);
            f.add_sample(p, &r.probe.contacts);
            const analysis::FieldMaps m = f.maps();
            const analysis::Profile pr = f.profile();
            ASSERT_TRUE(m.bins.has_stress());
            std::array<double, analysis::kStressComponents> expected{};
            double scale = 0.0;
            for (const core::ContactForce& c : r.probe.contacts) {
                const auto v = virial(c);
                for (std::size_t k = 0; k < v.size(); ++k) {
                    expected[k] += v[k];
                    scale = std::max(scale, std::abs(v[k]));
                }
            }
            const double volume = pl.params.channel.length * m.bin_y * m.bin_z;
            const double band = pl.params.channel.length * (pr.band_hi - pr.band_lo) * pr.bin;
            for (std::size_t k = 0; k < analysis::kStressComponents; ++k) {
                double maps = 0.0, profile = 0.0;
                for (std::size_t b = 0; b < m.bins.nu.size(); ++b)
                    maps += contact_part(m.bins, k, b) * volume;
                for (std::size_t b = 0; b < pr.bins.nu.size(); ++b)
                    profile += contact_part(pr.bins, k, b) * band;
                const std::string label = std::string(analysis::kStressNames[k]) + " bin " +
                                          std::to_string(bin) + " periodic " +
                                          std::to_string(periodic);
                EXPECT_NEAR(maps, expected[k], 1e-10 * scale * r.probe.contacts.size()) << label;
                EXPECT_NEAR(profile, expected[k], 1e-10 * scale * r.probe.contacts.size()) << label;
            }
            const analysis::WallProfile w = f.wall_profile();
            double fx = 0.0, fz = 0.0, normal = 0.0;
            for (std::size_t k = 0; k < w.fx.size(); ++k) {
                fx += w.fx[k] * w.bin;
                fz += w.fz[k] * w.bin;
                normal += w.normal[k] * w.bin;
            }
            const core::Vec3 walls = r.boundary.walls();
            EXPECT_NEAR(fx, walls.x, 1e-10 * (1.0 + std::abs(walls.x)));
            EXPECT_NEAR(fz, walls.z, 1e-10 * (1.0 + std::abs(walls.z)));
            EXPECT_NEAR(normal, r.boundary.walls_normal(), 1e-10 * (1.0 + normal));
            EXPECT_EQ(normal > 0.1, !periodic); // the walled pile does press on its walls
        }
    }
}

// Newton for the grains whose centres lie above a horizontal plane z: the contact forces
// crossing the plane are their total force less their weight and less what the boundaries
// put on them above the plane (a side wall's contact point is at the grain's height, the flat
// base's below every plane, a glued grain's on its surface: below that, the glued grains carry
// the load, and their own stress is not the flow's). The contact part of s_az, summed across
// the channel (times bin_y and the length), is that force averaged over the planes of the row
// (each contact's branch shared by length): it must match to rounding in every row, x and z,
// at one instant of a pile in motion. A per-grain split of the virial would miss by a contact
// force's share.
TEST(Stress, EveryRowCarriesTheForceOnTheGrainsAboveIt) {
    for (bool bumpy : {false, true}) {
        const Pile pl = pile(false, bumpy, 7);
        const Probed r = probe_after(pl, 30000);
        const core::Particles& p = r.probe.grains;
        for (double bin : {1.0, 0.25}) {
            measure::FieldAccumulator f(pl.params.channel, bin, 2);
            f.add_sample(p, &r.probe.contacts);
            const analysis::FieldMaps m = f.maps();
            const double length = pl.params.channel.length;
            const double scale = largest_force(p);
            for (std::size_t iz = 0; iz < m.nz; ++iz) {
                const double lo = iz * m.bin_z;
                double row_x = 0.0, row_z = 0.0, above_x = 0.0, above_z = 0.0;
                for (std::size_t iy = 0; iy < m.ny; ++iy) {
                    row_x += contact_part(m.bins, 4, iz * m.ny + iy) * m.bin_y * length;
                    row_z += contact_part(m.bins, 2, iz * m.ny + iy) * m.bin_y * length;
                }
                // The fraction of the row's planes that a point at height z lies above.
                const auto share = [&](double z) {
                    return std::clamp((z - lo) / m.bin_z, 0.0, 1.0);
                };
                for (std::size_t i = 0; i < p.size(); ++i) {
                    const core::Vec3 weight = p.mass[i] * r.probe.gravity;
                    above_x += share(p.z[i]) * (p.fx[i] - weight.x);
                    above_z += share(p.z[i]) * (p.fz[i] - weight.z);
                }
                for (const core::ContactForce& c : r.probe.contacts)
                    if (c.on_boundary()) {
                        above_x -= share(p.z[c.i] + c.branch.z) * c.force.x;
                        above_z -= share(p.z[c.i] + c.branch.z) * c.force.z;
                    }
                // The force from below on the grains above is minus what they push down with.
                EXPECT_NEAR(row_z, above_z, 1e-10 * scale * p.size())
                    << "bumpy " << bumpy << " bin " << bin << " row " << iz;
                EXPECT_NEAR(row_x, above_x, 1e-10 * scale * p.size())
                    << "bumpy " << bumpy << " bin " << bin << " row " << iz;
            }
        }
    }
}

// Simple shear u_x = g z under a stress with pressure P and shear stress tau = s_xz gives
// shear rate g, mu_eff = tau / P and I = g / sqrt(P / rho_p); rotating the flow (u_x = g y)
// gives the same rate. An empty bin has no rate; a bin without pressure no mu_eff.
TEST(Stress, RheologyOfAKnownField) {
    analysis::FieldMaps m;
    m.ny = 4;
    m.nz = 5;
    m.bin_y = 0.5;
    m.bin_z = 0.5;
    const std::size_t n = m.ny * m.nz;
    const double g = 0.8, P = 12.0, tau = 3.0;
    for (auto* v : {&m.bins.nu, &m.bins.vx, &m.bins.vy, &m.bins.vz, &m.bins.T}) v->assign(n, 0.0);
    for (auto& s : m.bins.stress) s.assign(n, 0.0);
    for (auto& s : m.bins.stress_kinetic) s.assign(n, 0.0);
    for (std::size_t b = 0; b < n; ++b) {
        m.bins.nu[b] = 0.5;
        m.bins.vx[b] = g * m.z(b / m.ny);
        for (std::size_t k = 0; k < 3; ++k) m.bins.stress[k][b] = P;
        m.bins.stress[4][b] = m.bins.stress[7][b] = -tau; // xz and zx
    }
    m.bins.nu[n - 1] = 0.0;                                        // an empty bin
    for (std::size_t k = 0; k < 3; ++k) m.bins.stress[k][0] = 0.0; // no pressure
    m.bins.stress[4][0] = m.bins.stress[7][0] = 0.0;
    const analysis::Rheology r = analysis::rheology_of(m, false);
    for (std::size_t b = 1; b < n - 1; ++b) {
        EXPECT_NEAR(r.shear_rate[b], g, 1e-12) << b;
        EXPECT_NEAR(r.pressure[b], P, 1e-12);
        EXPECT_NEAR(r.shear_stress[b], tau, 1e-12);
        EXPECT_NEAR(r.mu_eff[b], tau / P, 1e-12);
        EXPECT_NEAR(r.inertial_number[b], g / std::sqrt(P / analysis::kGrainDensity), 1e-12);
    }
    EXPECT_TRUE(std::isnan(r.shear_rate[n - 1]));
    EXPECT_TRUE(std::isnan(r.mu_eff[0]));
    // The same shear across the width.
    for (std::size_t b = 0; b < n; ++b) m.bins.vx[b] = g * m.y(b % m.ny);
    const analysis::Rheology across = analysis::rheology_of(m, false);
    EXPECT_NEAR(across.shear_rate[5], g, 1e-12);
    // The profile: a z gradient alone.
    analysis::Profile pr;
    pr.bin = 0.5;
    pr.bins.nu.assign(6, 0.6);
    pr.bins.vx.resize(6);
    pr.bins.vy.assign(6, 0.0);
    pr.bins.vz.assign(6, 0.0);
    pr.bins.T.assign(6, 0.0);
    for (std::size_t k = 0; k < 6; ++k) pr.bins.vx[k] = 2.0 * g * (k + 0.5) * pr.bin;
    const analysis::Rheology prof = analysis::rheology_of(pr);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(prof.shear_rate[k], 2.0 * g, 1e-12);
    EXPECT_TRUE(prof.pressure.empty()); // a profile without stress
}

// fields.csv carries the stress and reads back with it; a map without stress has none of the
// columns.
TEST(Stress, FieldsFileCarriesTheStressColumns) {
    const Pile pl = pile(false, false, 2);
    const Probed r = probe_after(pl, 30000);
    measure::FieldAccumulator f(pl.params.channel, 1.0, 1);
    f.add_sample(r.probe.grains, &r.probe.contacts);
    const std::string text = io::fields_csv(f.maps());
    const std::string header = text.substr(0, text.find('\n'));
    EXPECT_EQ(header, "y,z,nu,vx,vy,vz,T,s_xx,s_yy,s_zz,s_xy,s_xz,s_yz,s_yx,s_zx,s_zy,s_kin_xx,"
                      "s_kin_yy,s_kin_zz,s_kin_xy,s_kin_xz,s_kin_yz,pressure,shear_stress,mu_eff,"
                      "shear_rate,inertial_number");
    measure::FieldAccumulator bare(pl.params.channel, 1.0, 1);
    bare.add_sample(r.probe.grains);
    const std::string plain = io::fields_csv(bare.maps());
    EXPECT_EQ(plain.substr(0, plain.find('\n')), "y,z,nu,vx,vy,vz,T");
}
