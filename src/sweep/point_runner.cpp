#include "sweep/point_runner.hpp"

#include "app/export_state.hpp"
#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"
#include "app/run_simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/whole_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace chuteflow::sweep {

namespace {
// The point's kFinalState, exported from its final checkpoint unless it is there already
// (a point finished by an older build, or restored without its checkpoints).
std::filesystem::path final_state(const std::string& dir) {
    const std::filesystem::path file = std::filesystem::path(dir) / kFinalState;
    if (std::filesystem::exists(file)) return file;
    try {
        app::export_state(dir, file.string());
    } catch (const io::CheckpointError& e) {
        throw io::CheckpointError(fmt::format(
            "{} (nor a {}: delete the folder to run the point again)", e.what(), kFinalState));
    }
    return file;
}
} // namespace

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
                const std::filesystem::path from = final_state(plan.point_dir(out_dir, before));
                io::write_file_atomically(initial, io::read_required_file(from.string()));
                log << fmt::format("chuteflow sweep: point {} starts from the final state of {} "
                                   "({})\n",
                                   point.name, before.name, from.string());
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
        // Written again whenever the point finishes: one continued to a longer duration ends
        // in another state.
        if (!r.interrupted)
            app::export_state(dir, (std::filesystem::path(dir) / kFinalState).string());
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
