#include "app/prepared_run.hpp"

#include "core/hertz_mindlin.hpp"
#include "core/time_step.hpp"
#include "setup/glued_monolayer.hpp"
#include "setup/holdup.hpp"
#include "setup/init_file.hpp"
#include "setup/lattice_packing.hpp"
#include "setup/packing_helpers.hpp"
#include "setup/random_packing.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chuteflow::app {

namespace {
// An init file's grains must start clear of a bumpy base's glued grains.
void refuse_grains_in_the_base(const core::Particles& p, const core::BaseGrains& base,
                               const core::Channel& channel, const std::string& file) {
    if (base.empty()) return;
    const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
    const core::BaseLookup lookup(channel, base, r_max + base.radius);
    for (std::size_t i = 0; i < p.size(); ++i) {
        lookup.for_each_candidate(p.x[i], p.y[i], [&](std::uint32_t b) {
            const double reach = p.radius[i] + base.radius;
            if (core::norm2(core::glued_separation(channel, base, b, p.x[i], p.y[i], p.z[i])) <
                reach * reach)
                throw io::ConfigError(fmt::format(
                    "init.file: {}: grain {} (row {}) overlaps the bumpy base's glued grain at "
                    "({:.3f}, {:.3f}); the grains must start above z = {}",
                    file, p.id[i], p.id[i] + 1, base.x[b], base.y[b], 2.0 * base.radius));
        });
    }
}
} // namespace

PreparedRun prepare_run(const io::Config& config) {
    PreparedRun r;
    r.config = config;
    io::Config& c = r.config;
    core::Channel channel{c.geometry.length, c.geometry.width, c.geometry.periodic_y};

    if (c.base.kind == "bumpy") {
        try {
            r.params.base = setup::random_monolayer(channel, *c.base.grain_diameter,
                                                    static_cast<std::uint64_t>(c.run.seed));
        } catch (const std::invalid_argument& e) {
            throw io::ConfigError(std::string("base.grain_diameter: ") + e.what());
        }
    }
    const double floor = r.params.base.empty() ? 0.0 : 2.0 * r.params.base.radius;
    if (!c.init.file.empty()) {
        r.particles = setup::read_init_file(c.init.file, channel, c.grains.diameter);
        refuse_grains_in_the_base(r.particles, r.params.base, channel, c.init.file);
        setup::scale_motion(r.particles, c.init.velocity_scale);
    } else {
        if (!c.flow.mass_holdup && !c.flow.particles) c.flow.mass_holdup = io::kDefaultMassHoldup;
        const std::size_t n =
            c.flow.particles
                ? static_cast<std::size_t>(*c.flow.particles)
                : setup::grains_for_holdup(*c.flow.mass_holdup, c.geometry.length, c.geometry.width,
                                           c.grains.diameter, c.grains.polydispersity);
        if (n == 0) throw io::ConfigError("flow.mass_holdup: too small to hold a single grain");
        if (n > 50'000'000)
            throw io::ConfigError(
                fmt::format("flow: {} grains is more than this build handles", n));
        setup::PackingSpec spec{channel,
                                n,
                                c.grains.diameter,
                                c.grains.polydispersity,
                                c.init.temperature,
                                static_cast<std::uint64_t>(c.run.seed),
                                floor};
        try {
            r.particles = c.init.packing == "random" ? setup::random_packing(spec)
                                                     : setup::lattice_packing(spec);
        } catch (const std::invalid_argument& e) {
            throw io::ConfigError(std::string("geometry: ") + e.what());
        }
    }
    double volume = 0;
    for (double rad : r.particles.radius) volume += std::numbers::pi / 6.0 * std::pow(2.0 * rad, 3);
    r.mass_holdup = volume / (c.geometry.length * c.geometry.width);
    const std::size_t n = r.particles.size();
    r.derived_comment =
        c.flow.particles || !c.init.file.empty()
            ? fmt::format("mass_holdup = {} (derived from {} grains)", r.mass_holdup, n)
            : fmt::format("particles = {} (derived from mass_holdup)", n);

    core::EngineParams& p = r.params;
    p.channel = channel;
    // The pair a viscoelastic damping is set by (contact.restitution_speed): two grains of
    // grains.diameter (m* = m/2, R* = r/2) for the grains' material, one against a plane
    // (m* = m, R* = r) for the walls'.
    const double grain_radius = 0.5 * c.grains.diameter;
    const double reference_mass = core::grain_mass(c.grains.diameter);
    const auto material = [&](double restitution, double friction, double rolling_friction,
                              double pair_share) {
        core::ContactMaterial m{c.contact.stiffness.value_or(0.0),
                                c.contact.tangential_stiffness_ratio.value_or(0.0), restitution,
                                friction, c.contact.tangential_damping_ratio};
        m.rolling_friction = rolling_friction;
        if (c.contact.law == "hertz") {
            m.law = core::ContactLawKind::hertz;
            m.youngs_modulus = *c.contact.youngs_modulus;
            m.poisson_ratio = *c.contact.poisson_ratio;
            if (c.contact.restitution_speed)
                m.viscoelastic_time = core::HertzMindlin::viscoelastic_time(
                    restitution, *c.contact.restitution_speed,
                    core::HertzMindlin::effective_modulus(m.youngs_modulus, m.poisson_ratio),
                    pair_share * grain_radius, pair_share * reference_mass);
        }
        return m;
    };
    p.grain_contact =
        material(c.contact.restitution, c.contact.friction, c.contact.rolling_friction, 0.5);
    p.boundary_contact =
        material(c.wall.restitution, c.wall.friction, c.wall.rolling_friction, 1.0);
    const double theta = c.flow.angle_deg * std::numbers::pi / 180.0;
    p.gravity = {std::sin(theta), 0.0, -std::cos(theta)};
    p.skin = c.run.skin;

    const double lightest = *std::min_element(r.particles.mass.begin(), r.particles.mass.end());
    const double smallest = *std::min_element(r.particles.radius.begin(), r.particles.radius.end());
    r.contact_time =
        core::shortest_contact_time(p.grain_contact, p.boundary_contact, lightest, smallest);
    if (c.run.dt == 0.0) {
        c.run.dt = core::automatic_time_step(r.contact_time, c.output.sample_interval,
                                             c.run.steps_per_contact);
    } else if (!core::resolves_contact(c.run.dt, r.contact_time)) {
        throw io::ConfigError(fmt::format(
            "run.dt: {} cannot resolve a binary contact lasting {:.4g}; use at most {:.4g} "
            "(t_c/{}) or 0 for automatic",
            c.run.dt, r.contact_time, r.contact_time / core::kMinStepsPerContact,
            core::kMinStepsPerContact));
    }
    p.dt = c.run.dt;
    if (c.run.threads == 0) c.run.threads = omp_get_num_procs();
    p.threads = static_cast<int>(c.run.threads);

    // Counts are bounded before anything is allocated or written (and before a cast could
    // overflow): the paper's 2000 at the automatic step is 2e7 steps and 2e4 rows.
    const double rows = c.run.duration / c.output.sample_interval;
    if (!(rows <= kMaxRows))
        throw io::ConfigError(fmt::format(
            "output.sample_interval: {} over run.duration {} gives {:.3g} rows of the time "
            "series, more than the limit of {:.0e}; raise it or shorten the run",
            c.output.sample_interval, c.run.duration, rows, kMaxRows));
    const double steps = c.run.duration / p.dt;
    if (!(steps <= kMaxSteps))
        throw io::ConfigError(fmt::format(
            "run.duration: {:.3g} steps of {:.3g} (run.dt, or the automatic step of the shortest "
            "contact, {:.3g}), more than this build's limit of {:.0e}",
            steps, p.dt, r.contact_time, kMaxSteps));
    r.total_steps = static_cast<std::uint64_t>(std::llround(steps));
    if (r.total_steps == 0) throw io::ConfigError("run.duration: shorter than one time step");
    r.sample_every = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::llround(c.output.sample_interval / p.dt)));
    r.temperature_block_samples = static_cast<std::size_t>(
        std::max(1LL, std::llround(c.output.temperature_window / c.output.sample_interval)));
    // Snapshots and frames are taken at samples, where the loop stops anyway.
    const auto every_sample_multiple = [&](double interval, const char* key) -> std::uint64_t {
        if (interval <= 0) return 0;
        const double samples = interval / c.output.sample_interval;
        if (samples < 0.5 || std::abs(samples - std::round(samples)) > 1e-6 * samples)
            throw io::ConfigError(
                fmt::format("output.{}: {} must be a multiple of output.sample_interval ({})", key,
                            interval, c.output.sample_interval));
        return r.sample_every * static_cast<std::uint64_t>(std::llround(samples));
    };
    r.snapshot_every = every_sample_multiple(c.output.snapshot_interval, "snapshot_interval");
    r.frame_every = every_sample_multiple(c.output.frame_interval, "frame_interval");
    return r;
}

} // namespace chuteflow::app
