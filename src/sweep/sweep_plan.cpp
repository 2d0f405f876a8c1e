#include "sweep/sweep_plan.hpp"

#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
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
    c.init.file = (std::filesystem::path(point_dir(out_dir, p)) / kInitialState).string();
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
// Links each holdup's points along the angles (DESIGN.md, "Sweep file": continuation).
void chain_points(SweepPlan& plan) {
    const std::string& chain = plan.spec.chain;
    if (chain == "none") return;
    std::vector<double> angles = plan.spec.angles_deg;
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
    const std::size_t grid = plan.points.size();
    const auto find = [&](double angle, double holdup) {
        for (std::size_t i = 0; i < grid; ++i)
            if (plan.points[i].angle_deg == angle && plan.points[i].mass_holdup == holdup) return i;
        return grid;
    };
    for (double holdup : plan.spec.mass_holdups) {
        if (chain == "ascending" || chain == "both")
            for (std::size_t k = 1; k < angles.size(); ++k)
                plan.points[find(angles[k], holdup)].predecessor = find(angles[k - 1], holdup);
        if (chain == "descending" || chain == "both") {
            // "both": the descending chain continues from the top angle's ascending point.
            std::optional<std::size_t> previous;
            if (chain == "both") previous = find(angles.back(), holdup);
            for (std::size_t k = angles.size(); k-- > 0;) {
                if (chain == "both" && k + 1 == angles.size()) continue;
                SweepPoint p = plan.points[find(angles[k], holdup)];
                p.name += "_down";
                p.descending = true;
                p.predecessor = previous;
                previous = plan.points.size();
                plan.points.push_back(std::move(p));
            }
        }
    }
    if (chain == "descending") // only the descending points are run
        plan.points.erase(plan.points.begin(), plan.points.begin() + static_cast<long>(grid));
    if (chain == "descending")
        for (SweepPoint& p : plan.points)
            if (p.predecessor) *p.predecessor -= grid;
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
        for (double holdup : plan.spec.mass_holdups) {
            SweepPoint p;
            p.angle_deg = angle;
            p.mass_holdup = holdup;
            p.name = fmt::format("theta{}_H{}", angle, holdup);
            p.overrides = plan.spec.overrides;
            p.overrides.push_back(fmt::format("flow.angle_deg={}", angle));
            p.overrides.push_back(fmt::format("flow.mass_holdup={}", holdup));
            p.overrides.push_back(fmt::format("run.threads={}", plan.spec.threads_per_point));
            p.config = io::load_config(plan.spec.base, p.overrides); // refused here, early
            plan.points.push_back(std::move(p));
        }
    chain_points(plan);
    return plan;
}

bool point_finished(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir) {
    const std::string dir = plan.point_dir(out_dir, point);
    if (!std::filesystem::exists(std::filesystem::path(dir) / app::kPerformanceFile)) return false;
    if (point.predecessor && !std::filesystem::exists(std::filesystem::path(dir) / kInitialState))
        return false;
    // Compared with the resolved configuration (the automatic dt as the run chose it).
    return app::run_finished(dir, app::prepare_run(plan.run_config(out_dir, point)).config);
}

double point_work(const SweepPoint& point) {
    const io::Config& c = point.config;
    const double grains =
        point.mass_holdup * 6.0 * c.geometry.length * c.geometry.width / std::numbers::pi;
    return grains * c.run.duration;
}

} // namespace chuteflow::sweep
