#include "sweep/sweep_plan.hpp"

#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <numbers>

namespace chuteflow::sweep {

std::string SweepPlan::point_dir(const std::string& out_dir, const SweepPoint& p) const {
    return (std::filesystem::path(out_dir) / p.name).string();
}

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
    return plan;
}

bool point_finished(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir) {
    const std::string dir = plan.point_dir(out_dir, point);
    if (!std::filesystem::exists(std::filesystem::path(dir) / app::kPerformanceFile)) return false;
    // Compared with the resolved configuration (the automatic dt as the run chose it).
    return app::run_finished(dir, app::prepare_run(point.config).config);
}

double point_work(const SweepPoint& point) {
    const io::Config& c = point.config;
    const double grains =
        point.mass_holdup * 6.0 * c.geometry.length * c.geometry.width / std::numbers::pi;
    return grains * c.run.duration;
}

} // namespace chuteflow::sweep
