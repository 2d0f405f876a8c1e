#include "sweep/point_runner.hpp"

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
    std::filesystem::create_directories(dir);
    std::ofstream log(std::filesystem::path(dir) / kPointLog, std::ios::app);
    try {
        const app::PreparedRun prepared = app::prepare_run(point.config);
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
