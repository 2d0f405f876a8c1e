#include "app/run_simulation.hpp"

#include "analysis/steady_state.hpp"
#include "app/progress.hpp"
#include "app/run_directory.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/field_observer.hpp"
#include "measure/timeseries_observer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <span>
#include <vector>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTimeseriesColumns = {
    "t",       "vx_mean", "kinetic_energy", "com_z",    "median_z", "com_y",   "base_fx",
    "base_fy", "base_fz", "walls_fx",       "walls_fy", "walls_fz", "walls_fn"};

std::vector<double> row_values(const measure::TimeseriesRow& r) {
    const core::Vec3 walls = r.boundary.walls();
    return {r.t,
            r.vx_mean,
            r.kinetic_energy,
            r.com_z,
            r.median_z,
            r.com_y,
            r.boundary.base.x,
            r.boundary.base.y,
            r.boundary.base.z,
            walls.x,
            walls.y,
            walls.z,
            r.boundary.walls_normal()};
}

void prepare_directory(const RunOptions& o) {
    const fs::path dir(o.out_dir);
    if (fs::exists(dir / kConfigFile) && !o.fresh)
        throw io::ConfigError(fmt::format(
            "--out {}: already holds a run; choose another directory or pass --fresh to replace it",
            o.out_dir));
    fs::create_directories(dir);
    if (o.fresh)
        for (const char* f : {kConfigFile, kTimeseriesFile, kFieldsFile, kProfileFile, kSummaryFile,
                              kPerformanceFile})
            fs::remove(dir / f);
}

// The time series as it is written, kept in memory for the steady-state test and summary.
class TimeseriesSink {
public:
    explicit TimeseriesSink(const std::string& path) : csv_(path, kTimeseriesColumns) {
        for (const auto& c : kTimeseriesColumns) columns_[c];
    }
    void operator()(const measure::TimeseriesRow& r) {
        const auto values = row_values(r);
        csv_.row(values);
        csv_.flush();
        for (std::size_t c = 0; c < values.size(); ++c) columns_[kTimeseriesColumns[c]].push_back(values[c]);
    }
    const analysis::Columns& columns() const { return columns_; }
    // Kinetic energy over the last `window` of simulated time.
    bool steady_over(double window) const {
        const auto& t = columns_.at("t");
        const auto& ke = columns_.at("kinetic_energy");
        if (t.empty() || t.back() < window) return false;
        const auto first = std::lower_bound(t.begin(), t.end(), t.back() - window) - t.begin();
        return analysis::kinetic_energy_steady(std::span<const double>(ke).subspan(first)).steady;
    }

private:
    io::CsvWriter csv_;
    analysis::Columns columns_;
};

std::string performance_json(const PreparedRun& run, const core::Engine& engine, const RunResult& r) {
    return fmt::format("{{\n  \"threads\": {},\n  \"steps\": {},\n  \"elapsed_s\": {},\n"
                       "  \"grain_steps_per_s\": {},\n  \"neighbor_rebuilds\": {},\n"
                       "  \"dt\": {},\n  \"contact_time\": {}\n}}\n",
                       run.params.threads, engine.step(), r.elapsed_s, r.grain_steps_per_s,
                       engine.rebuilds(), run.params.dt, run.contact_time);
}

} // namespace

RunResult run_simulation(const PreparedRun& run, const RunOptions& options) {
    core::Engine engine(run.params, run.particles);
    prepare_directory(options);
    const std::string dir = options.out_dir;
    io::write_file_atomically((fs::path(dir) / kConfigFile).string(),
                              io::to_toml(run.config, run.derived_comment));

    TimeseriesSink sink((fs::path(dir) / kTimeseriesFile).string());
    measure::TimeseriesObserver timeseries(run.sample_every, [&](const measure::TimeseriesRow& r) { sink(r); });
    timeseries.sample_now(engine.view());

    const io::Config& c = run.config;
    const double dt = run.params.dt;
    const double duration = static_cast<double>(run.total_steps) * dt;
    measure::FieldAccumulator fields(run.params.channel, c.output.field_bin, run.params.threads);
    measure::FieldObserver field_observer(fields, run.sample_every, duration - c.output.field_window,
                                          duration);

    std::ostream null_stream(nullptr);
    ProgressReporter progress(options.log ? *options.log : null_stream, options.log_is_terminal,
                              run.total_steps, engine.particles().size());
    std::vector<core::Observer*> observers{&timeseries, &field_observer};
    if (options.log) observers.push_back(&progress);

    // Advance in slices: between them the fields are flushed (an interrupted run keeps its
    // averages so far) and, with run.stop_when_steady, steadiness is tested.
    std::uint64_t end_step = run.total_steps;
    const std::uint64_t slice = std::max<std::uint64_t>(
        run.sample_every, (run.total_steps / 20 / run.sample_every) * run.sample_every);
    bool steady_seen = false;
    while (engine.step() < end_step) {
        engine.advance(std::min(slice, end_step - engine.step()), observers);
        if (c.run.stop_when_steady && !steady_seen && sink.steady_over(c.output.field_window)) {
            // Steady: average the fields over one more window, then stop.
            steady_seen = true;
            const double now = engine.time();
            fields.reset();
            field_observer.set_window(now, now + c.output.field_window);
            end_step = std::min<std::uint64_t>(
                run.total_steps, engine.step() + static_cast<std::uint64_t>(std::llround(c.output.field_window / dt)));
        }
        if (fields.samples() > 0) write_fields(dir, fields.maps(), fields.profile());
    }
    if (options.log) progress.finish(engine.view());

    RunResult result;
    result.steps = engine.step();
    result.elapsed_s = progress.elapsed_s();
    result.grain_steps_per_s = static_cast<double>(result.steps) *
                               static_cast<double>(engine.particles().size()) / result.elapsed_s;
    std::optional<analysis::Profile> profile;
    if (fields.samples() > 0) profile = fields.profile();
    write_summary(dir, run, sink.columns(), profile);
    io::write_file_atomically((fs::path(dir) / kPerformanceFile).string(),
                              performance_json(run, engine, result));
    return result;
}

} // namespace chuteflow::app
