#include "sweep/sweep_plan.hpp"

#include "analysis/scaling.hpp"
#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace chuteflow::sweep {

std::string SweepPlan::point_dir(const std::string& out_dir, const SweepPoint& p) const {
    return (std::filesystem::path(out_dir) / p.name).string();
}

io::Config SweepPlan::run_config(const std::string& out_dir, const SweepPoint& p) const {
    if (!p.predecessor) return p.config;
    io::Config c = p.config;
    c.flow.mass_holdup.reset();
    c.flow.particles.reset();
    // Absolute, as a loaded configuration's init.file is: the run's config.toml records it,
    // and read back it must name the same file from any working directory.
    c.init.file = (std::filesystem::absolute(point_dir(out_dir, p)) / kInitialState)
                      .lexically_normal()
                      .string();
    if (spec.chain_velocity == "paper_law")
        c.init.velocity_scale =
            analysis::paper_law_speed_ratio(points[*p.predecessor].angle_deg, p.angle_deg);
    return c;
}

std::vector<std::vector<std::size_t>> SweepPlan::groups() const {
    std::vector<std::vector<std::size_t>> out;
    if (spec.chain == "none") {
        for (std::size_t i = 0; i < points.size(); ++i) out.push_back({i});
        return out;
    }
    // A point's group is its chain's first point's; within a group, predecessors first.
    std::vector<std::size_t> root(points.size());
    std::vector<std::size_t> order;
    std::vector<bool> placed(points.size(), false);
    const auto place = [&](auto&& self, std::size_t i) -> void {
        if (placed[i]) return;
        if (points[i].predecessor) self(self, *points[i].predecessor);
        root[i] = points[i].predecessor ? root[*points[i].predecessor] : i;
        placed[i] = true;
        order.push_back(i);
    };
    for (std::size_t i = 0; i < points.size(); ++i) place(place, i);
    std::vector<std::size_t> roots;
    for (std::size_t i : order) {
        auto it = std::find(roots.begin(), roots.end(), root[i]);
        if (it == roots.end()) {
            roots.push_back(root[i]);
            out.emplace_back();
            it = roots.end() - 1;
        }
        out[static_cast<std::size_t>(it - roots.begin())].push_back(i);
    }
    return out;
}

namespace {
// Links each holdup's points along the angles (DESIGN.md, "Sweep file": continuation). The
// grid's points chain from one grid angle to the next; a point added beyond the grid (the
// refinement's) continues from the nearest lower angle among the points before it, so that
// adding points never changes the start of one already planned.
void chain_points(SweepPlan& plan, std::size_t grid_points) {
    const std::string& chain = plan.spec.chain;
    if (chain == "none") return;
    const bool up = chain == "ascending" || chain == "both";
    const bool down = chain == "descending" || chain == "both";
    std::vector<double> angles = plan.spec.angles_deg;
    std::sort(angles.begin(), angles.end());
    const std::size_t primary = plan.points.size();
    // The nearest point among the first `before` of plan.points, of `descending` kind, at
    // `holdup`, below (or above) `angle`.
    const auto nearest = [&](std::size_t before, double angle, double holdup, bool descending,
                             bool below) -> std::optional<std::size_t> {
        std::optional<std::size_t> best;
        for (std::size_t j = 0; j < before; ++j) {
            const SweepPoint& q = plan.points[j];
            if (q.descending != descending || q.mass_holdup != holdup) continue;
            if (below ? !(q.angle_deg < angle) : !(q.angle_deg > angle)) continue;
            const double d = std::abs(q.angle_deg - angle);
            if (!best || d < std::abs(plan.points[*best].angle_deg - angle)) best = j;
        }
        return best;
    };
    if (up)
        for (std::size_t i = 0; i < primary; ++i)
            plan.points[i].predecessor =
                nearest(i < grid_points ? grid_points : i, plan.points[i].angle_deg,
                        plan.points[i].mass_holdup, false, true);
    if (down) {
        // Highest angles first within the grid, then the added points in their order.
        std::vector<std::size_t> order(primary);
        for (std::size_t i = 0; i < primary; ++i) order[i] = i;
        std::stable_sort(order.begin(), order.begin() + static_cast<long>(grid_points),
                         [&](std::size_t a, std::size_t b) {
                             return plan.points[a].angle_deg > plan.points[b].angle_deg;
                         });
        for (std::size_t i : order) {
            SweepPoint p = plan.points[i];
            // "both": the highest angle's ascending point is where the descending chain
            // starts, not a point of it.
            const auto higher = nearest(primary, p.angle_deg, p.mass_holdup, false, false);
            if (chain == "both" && !higher) continue;
            p.predecessor = nearest(plan.points.size(), p.angle_deg, p.mass_holdup, true, false);
            if (!p.predecessor && chain == "both") {
                double top = p.angle_deg;
                for (std::size_t j = 0; j < primary; ++j)
                    if (plan.points[j].mass_holdup == p.mass_holdup)
                        top = std::max(top, plan.points[j].angle_deg);
                p.predecessor = nearest(primary, top + 1.0, p.mass_holdup, false, true);
            }
            p.name += "_down";
            p.descending = true;
            plan.points.push_back(std::move(p));
        }
    }
    if (chain == "descending") { // only the descending points are run
        plan.points.erase(plan.points.begin(), plan.points.begin() + static_cast<long>(primary));
        for (SweepPoint& p : plan.points)
            if (p.predecessor) *p.predecessor -= primary;
    }
}
} // namespace

namespace {
SweepPoint make_point(const io::SweepSpec& spec, double angle, double holdup) {
    SweepPoint p;
    p.angle_deg = angle;
    p.mass_holdup = holdup;
    p.name = fmt::format("theta{}_H{}", angle, holdup);
    p.overrides = spec.overrides;
    p.overrides.push_back(fmt::format("flow.angle_deg={}", angle));
    p.overrides.push_back(fmt::format("flow.mass_holdup={}", holdup));
    p.overrides.push_back(fmt::format("run.threads={}", spec.threads_per_point));
    p.config = io::load_config(spec.base, p.overrides); // refused here, early
    return p;
}
} // namespace

SweepPlan plan_sweep(io::SweepSpec spec, std::int64_t threads_per_point) {
    const io::Config base = io::load_config(spec.base, spec.overrides);
    if (base.flow.particles)
        throw io::ConfigError(fmt::format("{}: flow.particles: a sweep sets flow.mass_holdup at "
                                          "each point; remove flow.particles from the base",
                                          spec.base));
    if (!base.init.file.empty())
        throw io::ConfigError(fmt::format(
            "{}: init.file: a sweep sets N from each point's holdup; remove init.file", spec.base));
    SweepPlan plan;
    spec.threads_per_point = std::max<std::int64_t>(1, threads_per_point);
    plan.spec = std::move(spec);
    for (double angle : plan.spec.angles_deg)
        for (double holdup : plan.spec.mass_holdups)
            plan.points.push_back(make_point(plan.spec, angle, holdup));
    const std::size_t grid_points = plan.points.size();
    for (const auto& [angle, holdup] : plan.spec.extra_points) {
        bool known = false;
        for (const SweepPoint& q : plan.points)
            known = known || (q.angle_deg == angle && q.mass_holdup == holdup);
        if (!known) plan.points.push_back(make_point(plan.spec, angle, holdup));
    }
    chain_points(plan, grid_points);
    return plan;
}

bool point_finished(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir) {
    const std::string dir = plan.point_dir(out_dir, point);
    if (!std::filesystem::exists(std::filesystem::path(dir) / app::kPerformanceFile)) return false;
    const io::Config planned = plan.run_config(out_dir, point);
    if (!point.predecessor || std::filesystem::exists(std::filesystem::path(dir) / kInitialState))
        // Compared with the resolved configuration (the automatic dt as the run chose it).
        return app::run_finished(dir, app::prepare_run(planned).config);
    // A chained point restored from committed files without the start it ran from
    // (python/bands_restore.py, where its predecessor's final state was not kept): its
    // config.toml, which names that start and the step the run resolved, must be the plan's.
    const std::filesystem::path stored_file = std::filesystem::path(dir) / app::kConfigFile;
    if (!std::filesystem::exists(stored_file)) return false;
    io::Config requested = planned;
    if (requested.run.dt == 0.0) requested.run.dt = io::load_config(stored_file.string()).run.dt;
    return app::run_finished(dir, requested);
}

double point_work(const SweepPoint& point) {
    const io::Config& c = point.config;
    const double grains =
        point.mass_holdup * 6.0 * c.geometry.length * c.geometry.width / std::numbers::pi;
    return grains * c.run.duration;
}

} // namespace chuteflow::sweep
