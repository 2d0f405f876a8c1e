#include "app/run_simulation.hpp"

#include "analysis/steady_state.hpp"
#include "app/build_provenance.hpp"
#include "app/checkpoint.hpp"
#include "app/frame_series.hpp"
#include "app/known_stop.hpp"
#include "app/progress.hpp"
#include "app/run_directory.hpp"
#include "app/run_lock.hpp"
#include "app/snapshot_series.hpp"
#include "app/stop_poll.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_reader.hpp"
#include "io/csv_writer.hpp"
#include "io/json_writer.hpp"
#include "io/run_files.hpp"
#include "io/stop_record.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/field_observer.hpp"
#include "measure/timeseries_observer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <vector>

#include <sys/resource.h>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

// The process's CPU time so far, user and system, all threads (s).
double process_cpu_s() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto seconds = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    return seconds(u.ru_utime) + seconds(u.ru_stime);
}

std::vector<double> row_values(const measure::TimeseriesRow& r) {
    const core::Vec3 walls = r.boundary.walls();
    return {r.t,     r.vx_mean,         r.kinetic_energy,          r.com_z,           r.median_z,
            r.com_y, r.boundary.base.x, r.boundary.base.y,         r.boundary.base.z, walls.x,
            walls.y, walls.z,           r.boundary.walls_normal(), r.core_y};
}

// A resume is checked against the checkpoint's own physics, whatever config.toml says (it
// may have been edited): its grain count, and from version 8 its whole configuration, with
// what a continuation may change (continuation_difference) aside.
void check_checkpoint_physics(const RunCheckpoint& c, const PreparedRun& run,
                              const std::string& dir) {
    if (c.engine.particles.size() != run.particles.size())
        throw io::ConfigError(fmt::format(
            "--out {}: its checkpoint holds {} grains, the configuration {}; choose another "
            "directory or pass --fresh",
            dir, c.engine.particles.size(), run.particles.size()));
    if (c.config_text.empty()) return;
    const io::Config made = io::parse_config(c.config_text, dir + "/" + kCheckpointFile, dir);
    const std::string diff = continuation_difference(made, run.config);
    if (!diff.empty())
        throw io::ConfigError(fmt::format("--out {}: its checkpoint was made with another "
                                          "configuration ({} differs); choose another directory "
                                          "or pass --fresh",
                                          dir, diff));
}

// A resumed run appends to its time series: refused (before anything is written) when the
// file's columns are not this build's (a run begun by an older build, before core_y).
void check_timeseries_columns(const std::string& dir) {
    std::ifstream in(fs::path(dir) / kTimeseriesFile);
    std::string header;
    std::getline(in, header);
    std::string expected;
    for (const std::string& c : kTimeseriesColumns) {
        if (!expected.empty()) expected += ',';
        expected += c;
    }
    if (header != expected)
        throw io::ConfigError(fmt::format(
            "--out {}: its {} has other columns than this build writes ({}); finish it with the "
            "build that began it, or pass --fresh",
            dir, kTimeseriesFile, header));
}

// Opens the run directory: a fresh start, or the checkpoint to continue from.
std::optional<RunCheckpoint> open_directory(const PreparedRun& run, const RunOptions& o,
                                            std::string& notice) {
    const fs::path dir(o.out_dir);
    const std::vector<const char*> files = {
        kConfigFile,     kTimeseriesFile,         kFieldsFile,        kFieldsHdf5File,
        kProfileFile,    kFinalMapFile,           kSummaryFile,       kPerformanceFile,
        kCheckpointFile, kPreviousCheckpointFile, kNewCheckpointFile, io::kStopRecordFile,
        io::kFramesFile, kWallProfileFile,        kBaseProfileFile};
    if (fs::exists(dir / kConfigFile) && !o.fresh) {
        const std::string diff =
            continuation_difference(io::load_config((dir / kConfigFile).string()), run.config);
        if (!diff.empty())
            throw io::ConfigError(
                fmt::format("--out {}: holds a run with another configuration ({} "
                            "differs); choose another directory or pass --fresh",
                            o.out_dir, diff));
        std::optional<RunCheckpoint> c = load_latest_checkpoint(o.out_dir, notice);
        if (c) {
            check_checkpoint_physics(*c, run, o.out_dir);
            check_timeseries_columns(o.out_dir);
            return c;
        }
        notice += "no checkpoint yet: starting again from t = 0\n";
    }
    fs::create_directories(dir);
    for (const char* f : files) fs::remove(dir / f);
    fs::remove_all(dir / kSnapshotDir);
    return std::nullopt;
}

// The time series as it is written, kept in memory for the steady-state test and summary.
class TimeseriesSink {
public:
    // A new file, or (append) the existing one, read back first.
    TimeseriesSink(const std::string& path, bool append)
        : columns_(append ? io::read_csv_columns(path) : analysis::Columns{}),
          csv_(path, kTimeseriesColumns, append) {
        for (const auto& c : kTimeseriesColumns) columns_[c];
    }
    std::uint64_t bytes() const { return csv_.bytes(); }
    void operator()(const measure::TimeseriesRow& r) {
        const auto values = row_values(r);
        csv_.row(values);
        csv_.flush();
        for (std::size_t c = 0; c < values.size(); ++c)
            columns_[kTimeseriesColumns[c]].push_back(values[c]);
    }
    const analysis::Columns& columns() const { return columns_; }
    // Kinetic energy over the last `window` of simulated time, or a bed of `grains` at rest.
    bool steady_over(double window, std::size_t grains) const {
        return analysis::steady_over_last(
            {columns_.at("t"), columns_.at("kinetic_energy"), columns_.at("vx_mean"), grains},
            window);
    }

private:
    analysis::Columns columns_;
    io::CsvWriter csv_;
};

// The run's cost over all its segments: what each took, and the measured ones' core-seconds
// and rate (a run resumed from a checkpoint of an older build has an unmeasured first one).
void add_segments(io::JsonObject& j, const std::vector<RunSegment>& segments, double dt,
                  std::size_t grains) {
    std::vector<io::JsonObject> rows;
    double core_s = 0, cpu_s = 0;
    bool all_cpu = true; // every measured segment has its CPU time
    std::uint64_t measured_steps = 0, unmeasured_steps = 0;
    for (const RunSegment& s : segments) {
        io::JsonObject row;
        row.number("from_t", static_cast<double>(s.from_step) * dt);
        row.number("to_t", static_cast<double>(s.to_step) * dt);
        row.integer("steps", s.to_step - s.from_step);
        if (s.measured()) {
            row.integer("threads", s.threads);
            row.number("elapsed_s", s.elapsed_s);
            core_s += s.elapsed_s * s.threads;
            measured_steps += s.to_step - s.from_step;
            if (s.cpu_s >= 0) {
                row.number("cpu_s", s.cpu_s);
                cpu_s += s.cpu_s;
            } else {
                row.null("cpu_s");
                all_cpu = false;
            }
        } else {
            row.null("threads");
            row.null("elapsed_s");
            row.null("cpu_s");
            unmeasured_steps += s.to_step - s.from_step;
        }
        rows.push_back(row);
    }
    const auto per = [&](double seconds) {
        return seconds > 0
                   ? static_cast<double>(measured_steps) * static_cast<double>(grains) / seconds
                   : std::nan("");
    };
    j.array("segments", rows);
    j.number("core_s", core_s);
    j.number("grain_steps_per_core_s", per(core_s));
    // The CPU time's account (null unless every measured segment has it): the cost whatever
    // shared the machine.
    j.number("cpu_s", all_cpu ? cpu_s : std::nan(""));
    j.number("grain_steps_per_cpu_s", all_cpu ? per(cpu_s) : std::nan(""));
    j.integer("unmeasured_steps", unmeasured_steps);
}

std::string performance_json(const PreparedRun& run, const core::Engine& engine, const RunResult& r,
                             const std::vector<RunSegment>& segments) {
    io::JsonObject j;
    j.integer("threads", static_cast<std::size_t>(run.params.threads));
    j.integer("steps", engine.step());
    j.number("elapsed_s", r.elapsed_s);
    j.number("grain_steps_per_s", r.grain_steps_per_s);
    j.integer("neighbor_rebuilds", engine.rebuilds());
    j.number("list_skin", engine.list_skin()); // the last list's (run.skin 0: automatic)
    j.number("dt", run.params.dt);
    j.number("contact_time", run.contact_time);
    add_segments(j, segments, run.params.dt, engine.particles().size());
    io::provenance_json(j, build_provenance());
    return j.text();
}

// The run; `writing` is set once it has begun to change the directory's files.
RunResult simulate(const PreparedRun& run, const RunOptions& options, bool& writing) {
    const RunLock lock(options.out_dir); // one run at a time in a directory
    std::string notice;
    std::optional<RunCheckpoint> resume = open_directory(run, options, notice);
    const std::string dir = options.out_dir;
    const fs::path d(dir);
    if (resume) {
        if (resume->engine.step > run.total_steps)
            throw io::ConfigError(
                fmt::format("run.duration: {} is shorter than the {} already "
                            "simulated in {}",
                            run.config.run.duration,
                            static_cast<double>(resume->engine.step) * run.params.dt, dir));
        if (!fs::exists(d / kTimeseriesFile) ||
            fs::file_size(d / kTimeseriesFile) < resume->timeseries_bytes)
            throw CheckpointError(dir + "/" + kTimeseriesFile +
                                  " is shorter than at the checkpoint");
    }
    core::Engine engine = resume ? core::Engine(run.params, std::move(resume->engine))
                                 : core::Engine(run.params, run.particles);
    if (resume) {
        // Drop the rows written after the checkpoint: they will be written again.
        fs::resize_file(d / kTimeseriesFile, resume->timeseries_bytes);
    }
    // performance.json marks a finished run (run_finished): not while this one runs.
    writing = true;
    fs::remove(d / kPerformanceFile);
    io::write_file_atomically((d / kConfigFile).string(),
                              io::to_toml(run.config, run.derived_comment) +
                                  io::provenance_comment(build_provenance()));

    std::optional<SnapshotSeries> snapshots;
    if (run.snapshot_every) {
        snapshots.emplace(dir, engine.step(), run.params.dt);
        if (!resume) snapshots->write(engine);
    }

    TimeseriesSink sink((d / kTimeseriesFile).string(), resume.has_value());
    measure::TimeseriesObserver timeseries(run.params.channel, run.sample_every,
                                           [&](const measure::TimeseriesRow& r) { sink(r); });
    if (resume)
        timeseries.restore(resume->timeseries_partial);
    else
        timeseries.sample_now(engine.view());

    const io::Config& c = run.config;
    const double dt = run.params.dt;
    const double duration = static_cast<double>(run.total_steps) * dt;
    measure::FieldAccumulator fields(run.params.channel, c.output.field_bin, run.params.threads,
                                     run.temperature_block_samples);
    measure::FieldObserver field_observer(fields, run.sample_every,
                                          duration - c.output.field_window, duration);
    std::uint64_t end_step = run.total_steps;
    bool steady_seen = false;
    if (resume) {
        steady_seen = resume->steady_seen;
        const bool window_kept =
            steady_seen || (resume->field_stop == duration &&
                            resume->field_start == duration - c.output.field_window);
        if (window_kept && !resume->fields_usable)
            throw CheckpointError(fmt::format(
                "{}: the checkpoint comes from an older build whose field sums this one "
                "cannot continue; extend run.duration (the averaging window then starts "
                "over) or pass --fresh",
                dir));
        if (steady_seen) {
            end_step = std::min(end_step, resume->end_step);
            field_observer.set_window(resume->field_start, resume->field_stop);
            fields.restore(std::move(resume->fields));
        } else if (window_kept) {
            fields.restore(std::move(resume->fields));
        } // else the duration changed: the averaging window moved, its sums start over
    }
    // run.stop_when_known: the rule decides where the window starts and the run ends.
    std::optional<KnownStop> known;
    if (c.run.stop_when_known) {
        known.emplace(run, fields, field_observer);
        if (resume && resume->known_stop) known->restore(std::move(*resume->known_stop));
    }
    RunResult result;
    if (options.log && !notice.empty()) *options.log << notice;
    if (options.log && resume)
        *options.log << fmt::format("chuteflow: continuing from the checkpoint at t = {}\n",
                                    engine.time());

    std::ostream null_stream(nullptr);
    ProgressReporter progress(options.log ? *options.log : null_stream, options.log_is_terminal,
                              end_step, engine.particles().size());
    std::vector<core::Observer*> observers{&timeseries, &field_observer};
    if (known) observers.push_back(&known->observer());
    if (options.log) observers.push_back(&progress);

    // The segments before this one (the checkpoint's), then this one up to now.
    const std::uint64_t start_step = engine.step();
    const double cpu_at_start = process_cpu_s();
    const std::vector<RunSegment> earlier = resume ? resume->segments : std::vector<RunSegment>{};
    const auto segments_so_far = [&] {
        std::vector<RunSegment> all = earlier;
        if (engine.step() > start_step)
            all.push_back({.from_step = start_step,
                           .to_step = engine.step(),
                           .threads = static_cast<std::uint32_t>(run.params.threads),
                           .elapsed_s = progress.elapsed_s(),
                           .cpu_s = process_cpu_s() - cpu_at_start});
        return all;
    };
    // The x-averaged maps of the grains now (one sample): the final map and the frames.
    const auto sample_maps = [&] {
        measure::FieldAccumulator now(run.params.channel, c.output.field_bin, run.params.threads);
        now.add_sample(engine.view().particles);
        return now.maps();
    };
    std::optional<FrameSeries> frames;
    if (run.frame_every) frames.emplace(dir, resume ? engine.time() : -1.0);
    auto checkpoint = [&] {
        write_fields(dir, fields);
        io::write_file_atomically((d / kFinalMapFile).string(), io::fields_csv(sample_maps()));
        if (frames) frames->write();
        RunCheckpoint ck{.engine = engine.state(),
                         .fields = fields.state(),
                         .field_start = field_observer.start(),
                         .field_stop = field_observer.stop(),
                         .steady_seen = steady_seen || (known && known->state().averaging),
                         .end_step = end_step,
                         .timeseries_bytes = sink.bytes(),
                         .timeseries_partial = timeseries.partial(),
                         .segments = segments_so_far(),
                         .known_stop = std::nullopt,
                         .config_text = io::to_toml(run.config)};
        if (known) {
            ck.known_stop = known->saved();
            io::write_file_atomically((d / io::kStopRecordFile).string(),
                                      io::stop_record_toml(known->state()));
        }
        write_checkpoint(dir, ck);
    };

    // Advance sample by sample; between samples come checkpoints, field flushes and the
    // steady-state test of run.stop_when_steady. A stop request is also looked at inside an
    // interval, every StopPoll::kTarget of wall time (an interval can last minutes: a
    // million grains, or a tiny dt), and answered by a checkpoint that holds the interval's
    // time-series sums.
    const auto steps_of = [dt](double t) {
        return static_cast<std::uint64_t>(std::llround(t / dt));
    };
    const std::uint64_t checkpoint_every =
        c.output.checkpoint_interval > 0
            ? std::max<std::uint64_t>(1, steps_of(c.output.checkpoint_interval))
            : 0;
    const std::uint64_t flush_every =
        std::max<std::uint64_t>(run.sample_every, run.total_steps / 20);
    std::uint64_t last_checkpoint = engine.step(), last_flush = engine.step();
    StopPoll poll;
    const auto stop_requested = [&] {
        return options.stop_requested && options.stop_requested->load();
    };
    while (engine.step() < end_step) {
        const std::uint64_t to_sample =
            std::min(run.sample_every - engine.step() % run.sample_every, end_step - engine.step());
        if (options.stop_requested) {
            const std::uint64_t steps = std::min(to_sample, poll.steps());
            poll.start();
            engine.advance(steps, observers);
            poll.took(steps);
        } else {
            engine.advance(to_sample, observers);
        }
        const std::uint64_t step = engine.step();
        if (step % run.sample_every != 0 && step != end_step) {
            if (!stop_requested()) continue;
            checkpoint();
            result.interrupted = true;
            break;
        }
        if (c.run.stop_when_steady && !steady_seen &&
            step % (analysis::kSteadyTestEvery * run.sample_every) == 0 &&
            sink.steady_over(c.output.field_window, engine.particles().size())) {
            // Steady: average the fields over one more window, then stop.
            steady_seen = true;
            fields.reset();
            field_observer.set_window(engine.time(), engine.time() + c.output.field_window);
            end_step = std::min(run.total_steps, step + steps_of(c.output.field_window));
        }
        if (known && (step % run.sample_every == 0 || step == end_step))
            end_step = known->after_sample(step, sink.columns(), end_step);
        progress.set_end(end_step);
        if (snapshots && step % run.snapshot_every == 0) snapshots->write(engine);
        if (frames && step % run.frame_every == 0) {
            // In the averaging window, as the field observer samples it.
            const double t = engine.time(), slack = 0.5 * dt;
            if (t + slack >= field_observer.start() && t - slack <= field_observer.stop())
                frames->add(t, sample_maps(), field_observer.start());
        }
        if (stop_requested()) {
            checkpoint();
            result.interrupted = true;
            break;
        }
        if (checkpoint_every && step - last_checkpoint >= checkpoint_every) {
            checkpoint();
            last_checkpoint = last_flush = step;
        } else if (step - last_flush >= flush_every && fields.samples() > 0) {
            write_fields(dir, fields);
            last_flush = step;
        }
    }
    if (options.log) progress.finish(engine.view());

    result.steps = engine.step() - start_step;
    result.t_end = engine.time();
    result.elapsed_s = progress.elapsed_s();
    result.grain_steps_per_s = static_cast<double>(result.steps) *
                               static_cast<double>(engine.particles().size()) / result.elapsed_s;
    if (result.interrupted) return result;
    checkpoint(); // the final state: a later, longer run continues from here
    std::optional<analysis::Profile> profile, base;
    std::optional<analysis::FieldMaps> maps;
    if (fields.samples() > 0) {
        profile = fields.profile();
        maps = fields.maps();
        base = fields.base_profile();
    }
    SummaryWindow window;
    if (known) window.record = known->state();
    write_summary(dir, summarize_run(run, sink.columns(), profile, maps ? &*maps : nullptr,
                                     base ? &*base : nullptr, window));
    io::write_file_atomically((d / kPerformanceFile).string(),
                              performance_json(run, engine, result, segments_so_far()));
    return result;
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
