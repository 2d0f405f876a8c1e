#include "sweep/point_runner.hpp"

#include "app/export_state.hpp"
#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"
#include "app/run_simulation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace chuteflow::sweep {

PointResult run_point(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir,
                      const std::atomic<bool>* stop_requested) {
    PointResult result;
    const std::string dir = plan.point_dir(out_dir, point);
    const auto start = std::chrono::steady_clock::now();
    // A chained point runs after its predecessor (this process runs it first if need be:
    // `--point` on a chain's last point runs the whole chain).
    if (point.predecessor) {
        const SweepPoint& before = plan.points[*point.predecessor];
        if (!point_finished(plan, before, out_dir)) {
            const PointResult r = run_point(plan, before, out_dir, stop_requested);
            if (r.outcome == PointOutcome::failed) {
                result.message =
                    fmt::format("its predecessor {} failed: {}", before.name, r.message);
                return result;
            }
            if (r.outcome == PointOutcome::interrupted) {
                result.outcome = PointOutcome::interrupted;
                return result;
            }
        }
    }
    std::filesystem::create_directories(dir);
    std::ofstream log(std::filesystem::path(dir) / kPointLog, std::ios::app);
    try {
        if (point.predecessor) {
            const std::string initial = (std::filesystem::path(dir) / kInitialState).string();
            const SweepPoint& before = plan.points[*point.predecessor];
            if (!std::filesystem::exists(initial)) {
                const app::ExportedState e =
                    app::export_state(plan.point_dir(out_dir, before), initial);
                log << fmt::format("chuteflow sweep: point {} starts from the final state of {} "
                                   "({} grains at t = {})\n",
                                   point.name, before.name, e.grains, e.time);
            }
        }
        const app::PreparedRun prepared = app::prepare_run(plan.run_config(out_dir, point));
        if (prepared.config.init.velocity_scale != 1.0)
            log << fmt::format("chuteflow sweep: point {} starts with its predecessor's "
                               "velocities and spins x {:.6g} (chain_velocity)\n",
                               point.name, prepared.config.init.velocity_scale);
        if (app::run_finished(dir, prepared.config)) {
            result.outcome = PointOutcome::already_finished;
            return result;
        }
        log << fmt::format("chuteflow sweep: point {}: {} grains, theta = {} deg, H = {}\n",
                           point.name, prepared.particles.size(), point.angle_deg,
                           point.mass_holdup);
        app::RunOptions options{dir, false, &log, false, stop_requested};
        const app::RunResult r = app::run_simulation(prepared, options);
        result.outcome = r.interrupted ? PointOutcome::interrupted : PointOutcome::finished;
    } catch (const std::exception& e) {
        result.outcome = PointOutcome::failed;
        result.message = e.what();
        log << "chuteflow: error: " << e.what() << '\n';
    }
    result.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

} // namespace chuteflow::sweep
