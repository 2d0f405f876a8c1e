#include "app/run_simulation.hpp"

#include "app/run_lock.hpp"
#include "app/run_loop.hpp"
#include "app/run_opening.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>

namespace chuteflow::app {

namespace {

// The run; `writing` is set once it has begun to change the directory's files.
RunResult simulate(const PreparedRun& run, const RunOptions& options, bool& writing) {
    const RunLock lock(options.out_dir); // one run at a time in a directory
    std::string notice;
    std::optional<io::RunCheckpoint> resume = open_run_directory(run, options, notice);
    RunLoop loop(run, options, std::move(resume), notice, writing);
    return loop.run();
}

} // namespace

RunResult run_simulation(const PreparedRun& run, const RunOptions& options) {
    bool writing = false;
    try {
        return simulate(run, options, writing);
    } catch (const core::SimulationFault& e) {
        // The engine says what happened; the keys that change it are the configuration's.
        throw core::SimulationFault(
            fmt::format("{}; raise contact.{} or lower run.dt", e.what(),
                        run.config.contact.law == "hertz" ? "youngs_modulus" : "stiffness"));
    } catch (const std::exception& e) {
        // Bad input before anything was written stays bad input; a failure once the run has
        // written (a full disk, a vanished directory) stops it with what it wrote kept.
        if (writing) throw RunStopped(e.what());
        throw;
    }
}

} // namespace chuteflow::app
