#include "app/run_simulation.hpp"

#include "app/progress.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "measure/timeseries_observer.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <vector>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTimeseriesColumns = {
    "t",       "vx_mean", "kinetic_energy", "com_z",    "median_z", "com_y",
    "base_fx", "base_fy", "base_fz",        "walls_fx", "walls_fy", "walls_fz"};

void write_row(io::CsvWriter& csv, const measure::TimeseriesRow& r) {
    csv.row({r.t, r.vx_mean, r.kinetic_energy, r.com_z, r.median_z, r.com_y, r.boundary.base.x,
             r.boundary.base.y, r.boundary.base.z, r.boundary.walls.x, r.boundary.walls.y,
             r.boundary.walls.z});
}

void prepare_directory(const RunOptions& o) {
    const fs::path dir(o.out_dir);
    if (fs::exists(dir / "config.toml") && !o.fresh)
        throw io::ConfigError(fmt::format(
            "--out {}: already holds a run; choose another directory or pass --fresh to replace it",
            o.out_dir));
    fs::create_directories(dir);
    if (o.fresh)
        for (const char* f : {"config.toml", "timeseries.csv", "summary.json"}) fs::remove(dir / f);
}

std::string summary_json(const PreparedRun& run, const core::Engine& engine,
                         const measure::TimeseriesRow& last, const RunResult& result) {
    const io::Config& c = run.config;
    return fmt::format(
        "{{\n"
        "  \"N\": {},\n  \"mass_holdup\": {},\n  \"angle_deg\": {},\n"
        "  \"length\": {},\n  \"width\": {},\n  \"periodic_y\": {},\n"
        "  \"dt\": {},\n  \"contact_time\": {},\n  \"steps\": {},\n  \"t_end\": {},\n"
        "  \"vx_mean_end\": {},\n  \"com_z_end\": {},\n  \"median_z_end\": {},\n"
        "  \"threads\": {},\n  \"elapsed_s\": {},\n  \"grain_steps_per_s\": {},\n"
        "  \"neighbor_rebuilds\": {}\n}}\n",
        engine.particles().size(), run.mass_holdup, c.flow.angle_deg, c.geometry.length,
        c.geometry.width, c.geometry.periodic_y, c.run.dt, run.contact_time, engine.step(),
        engine.time(), last.vx_mean, last.com_z, last.median_z, c.run.threads, result.elapsed_s,
        result.grain_steps_per_s, engine.rebuilds());
}

} // namespace

RunResult run_simulation(const PreparedRun& run, const RunOptions& options) {
    core::Engine engine(run.params, run.particles);
    prepare_directory(options);
    const fs::path dir(options.out_dir);
    io::write_file_atomically((dir / "config.toml").string(),
                              io::to_toml(run.config, run.derived_comment));

    io::CsvWriter csv((dir / "timeseries.csv").string(), kTimeseriesColumns);
    measure::TimeseriesRow last;
    measure::TimeseriesObserver timeseries(run.sample_every, [&](const measure::TimeseriesRow& r) {
        write_row(csv, r);
        csv.flush();
        last = r;
    });
    timeseries.sample_now(engine.view());

    std::ostream null_stream(nullptr);
    ProgressReporter progress(options.log ? *options.log : null_stream, options.log_is_terminal,
                              run.total_steps, engine.particles().size());
    std::vector<core::Observer*> observers{&timeseries};
    if (options.log) observers.push_back(&progress);

    engine.advance(run.total_steps, observers);
    if (options.log) progress.finish(engine.view());

    RunResult result;
    result.steps = engine.step();
    result.elapsed_s = progress.elapsed_s();
    result.grain_steps_per_s = static_cast<double>(result.steps) *
                               static_cast<double>(engine.particles().size()) / result.elapsed_s;
    io::write_file_atomically((dir / "summary.json").string(),
                              summary_json(run, engine, last, result));
    return result;
}

} // namespace chuteflow::app
