#include "app/run_loop.hpp"

#include "analysis/steady_state.hpp"
#include "app/build_provenance.hpp"
#include "app/run_cost.hpp"
#include "app/run_directory.hpp"
#include "app/stop_poll.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/provenance_comment.hpp"
#include "io/run_files.hpp"
#include "io/stop_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

core::Engine make_engine(const PreparedRun& run, std::optional<io::RunCheckpoint>& resume) {
    return resume ? core::Engine(run.params, std::move(resume->engine))
                  : core::Engine(run.params, run.particles);
}

// Before the time series is opened: the rows written after the checkpoint dropped (they will
// be written again), performance.json (it marks a finished run) removed while this one runs,
// config.toml written.
std::string prepare_directory(const PreparedRun& run, const std::string& dir,
                              const std::optional<io::RunCheckpoint>& resume, bool& writing) {
    const fs::path d(dir);
    if (resume) fs::resize_file(d / kTimeseriesFile, resume->timeseries_bytes);
    writing = true;
    fs::remove(d / kPerformanceFile);
    io::write_file_atomically((d / kConfigFile).string(),
                              io::to_toml(run.config, run.derived_comment) +
                                  io::provenance_comment(build_provenance()));
    return (d / kTimeseriesFile).string();
}

} // namespace

RunLoop::RunLoop(const PreparedRun& run, const RunOptions& options,
                 std::optional<io::RunCheckpoint> resume, const std::string& notice, bool& writing)
    : run_(run), options_(options), dir_(options.out_dir), engine_(make_engine(run, resume)),
      sink_(prepare_directory(run, dir_, resume, writing), resume.has_value()),
      timeseries_(run.params.channel, run.sample_every,
                  [this](const measure::TimeseriesRow& r) { sink_(r); }),
      fields_(run.params.channel, run.config.output.field_bin, run.params.threads,
              run.temperature_block_samples),
      field_observer_(fields_, run.sample_every,
                      static_cast<double>(run.total_steps) * run.params.dt -
                          run.config.output.field_window,
                      static_cast<double>(run.total_steps) * run.params.dt),
      end_step_(run.total_steps),
      progress_(options.log ? *options.log : null_stream_, options.log_is_terminal, run.total_steps,
                engine_.particles().size()) {
    if (run.snapshot_every) {
        snapshots_.emplace(dir_, engine_.step(), run.params.dt);
        if (!resume) snapshots_->write(engine_);
    }
    if (resume)
        timeseries_.restore(resume->timeseries_partial);
    else
        timeseries_.sample_now(engine_.view());
    if (resume) restore_window(*resume);
    if (run.config.run.stop_when_known) {
        known_.emplace(run, fields_, field_observer_);
        if (resume && resume->known_stop) known_->restore(std::move(*resume->known_stop));
    }
    if (options.log && !notice.empty()) *options.log << notice;
    if (options.log && resume)
        *options.log << fmt::format("chuteflow: continuing from the checkpoint at t = {}\n",
                                    engine_.time());
    progress_.set_end(end_step_);
    observers_ = {&timeseries_, &field_observer_};
    if (known_) observers_.push_back(&known_->observer());
    if (options.log) observers_.push_back(&progress_);
    if (resume) earlier_ = resume->segments;
    start_step_ = engine_.step();
    cpu_at_start_ = process_cpu_s();
    if (run.frame_every) frames_.emplace(dir_, resume ? engine_.time() : -1.0);
    const io::Config& c = run.config;
    checkpoint_every_ = c.output.checkpoint_interval > 0
                            ? std::max<std::uint64_t>(1, steps_of(c.output.checkpoint_interval))
                            : 0;
    flush_every_ = std::max<std::uint64_t>(run.sample_every, run.total_steps / 20);
    last_checkpoint_ = last_flush_ = engine_.step();
}

// The averaging window a checkpoint was taken in: kept when the run continues it, started
// over when run.duration moved it.
void RunLoop::restore_window(io::RunCheckpoint& resume) {
    const io::Config& c = run_.config;
    const double duration = static_cast<double>(run_.total_steps) * run_.params.dt;
    steady_seen_ = resume.steady_seen;
    const bool window_kept =
        steady_seen_ ||
        (resume.field_stop == duration && resume.field_start == duration - c.output.field_window);
    if (window_kept && !resume.fields_usable)
        throw io::CheckpointError(
            fmt::format("{}: the checkpoint comes from an older build whose field sums this one "
                        "cannot continue; extend run.duration (the averaging window then starts "
                        "over) or pass --fresh",
                        dir_));
    if (steady_seen_) {
        end_step_ = std::min(end_step_, resume.end_step);
        field_observer_.set_window(resume.field_start, resume.field_stop);
        fields_.restore(std::move(resume.fields));
    } else if (window_kept) {
        fields_.restore(std::move(resume.fields));
    } // else the duration changed: the averaging window moved, its sums start over
}

std::uint64_t RunLoop::steps_of(double t) const {
    return static_cast<std::uint64_t>(std::llround(t / run_.params.dt));
}

std::vector<io::RunSegment> RunLoop::segments_so_far() const {
    std::vector<io::RunSegment> all = earlier_;
    if (engine_.step() > start_step_)
        all.push_back({.from_step = start_step_,
                       .to_step = engine_.step(),
                       .threads = static_cast<std::uint32_t>(run_.params.threads),
                       .elapsed_s = progress_.elapsed_s(),
                       .cpu_s = process_cpu_s() - cpu_at_start_});
    return all;
}

analysis::FieldMaps RunLoop::sample_maps() const {
    measure::FieldAccumulator now(run_.params.channel, run_.config.output.field_bin,
                                  run_.params.threads);
    now.add_sample(engine_.view().particles);
    return now.maps();
}

void RunLoop::checkpoint() {
    const fs::path d(dir_);
    write_fields(dir_, fields_);
    io::write_file_atomically((d / kFinalMapFile).string(), io::fields_csv(sample_maps()));
    if (frames_) frames_->write();
    io::RunCheckpoint ck{.engine = engine_.state(),
                         .fields = fields_.state(),
                         .field_start = field_observer_.start(),
                         .field_stop = field_observer_.stop(),
                         .steady_seen = steady_seen_ || (known_ && known_->state().averaging),
                         .end_step = end_step_,
                         .timeseries_bytes = sink_.bytes(),
                         .timeseries_partial = timeseries_.partial(),
                         .segments = segments_so_far(),
                         .known_stop = std::nullopt,
                         .config_text = io::to_toml(run_.config)};
    if (known_) {
        ck.known_stop = known_->saved();
        io::write_file_atomically((d / io::kStopRecordFile).string(),
                                  io::stop_record_toml(known_->state()));
    }
    io::write_checkpoint(dir_, ck);
}

// After the sample at `step` (or the run's last step).
void RunLoop::after_sample(std::uint64_t step) {
    const io::Config& c = run_.config;
    if (c.run.stop_when_steady && !steady_seen_ &&
        step % (analysis::kSteadyTestEvery * run_.sample_every) == 0 &&
        sink_.steady_over(c.output.field_window, engine_.particles().size())) {
        // Steady: average the fields over one more window, then stop.
        steady_seen_ = true;
        fields_.reset();
        field_observer_.set_window(engine_.time(), engine_.time() + c.output.field_window);
        end_step_ = std::min(run_.total_steps, step + steps_of(c.output.field_window));
    }
    if (known_) {
        const analysis::StopState before = known_->state();
        end_step_ = known_->after_sample(step, sink_.columns(), end_step_);
        const std::string change = analysis::describe_change(before, known_->state());
        if (options_.log && !change.empty()) progress_.note("chuteflow: " + change);
    }
    progress_.set_end(end_step_);
    if (snapshots_ && step % run_.snapshot_every == 0) snapshots_->write(engine_);
    if (frames_ && step % run_.frame_every == 0) {
        // In the averaging window, as the field observer samples it.
        const double t = engine_.time(), slack = 0.5 * run_.params.dt;
        if (t + slack >= field_observer_.start() && t - slack <= field_observer_.stop())
            frames_->add(t, sample_maps(), field_observer_.start());
    }
}

// Advance sample by sample; between samples come checkpoints, field flushes and the stop
// rules. A stop request is also looked at inside an interval, every StopPoll::kTarget of wall
// time (an interval can last minutes: a million grains, or a tiny dt), and answered by a
// checkpoint that holds the interval's time-series sums.
RunResult RunLoop::run() {
    StopPoll poll;
    const auto stop_requested = [&] {
        return options_.stop_requested && options_.stop_requested->load();
    };
    const std::uint64_t every = run_.sample_every;
    while (engine_.step() < end_step_) {
        const std::uint64_t to_sample =
            std::min(every - engine_.step() % every, end_step_ - engine_.step());
        if (options_.stop_requested) {
            const std::uint64_t steps = std::min(to_sample, poll.steps());
            poll.start();
            engine_.advance(steps, observers_);
            poll.took(steps);
        } else {
            engine_.advance(to_sample, observers_);
        }
        const std::uint64_t step = engine_.step();
        if (step % every != 0 && step != end_step_) {
            if (!stop_requested()) continue;
            checkpoint();
            result_.interrupted = true;
            break;
        }
        after_sample(step);
        if (stop_requested()) {
            checkpoint();
            result_.interrupted = true;
            break;
        }
        if (checkpoint_every_ && step - last_checkpoint_ >= checkpoint_every_) {
            checkpoint();
            last_checkpoint_ = last_flush_ = step;
        } else if (step - last_flush_ >= flush_every_ && fields_.samples() > 0) {
            write_fields(dir_, fields_);
            last_flush_ = step;
        }
    }
    if (options_.log) progress_.finish(engine_.view());
    result_.steps = engine_.step() - start_step_;
    result_.t_end = engine_.time();
    result_.elapsed_s = progress_.elapsed_s();
    result_.grain_steps_per_s = static_cast<double>(result_.steps) *
                                static_cast<double>(engine_.particles().size()) / result_.elapsed_s;
    if (!result_.interrupted) finish();
    return result_;
}

// The final checkpoint (a later, longer run continues from here), the summary and the cost.
void RunLoop::finish() {
    checkpoint();
    std::optional<analysis::Profile> profile, base;
    std::optional<analysis::FieldMaps> maps;
    if (fields_.samples() > 0) {
        profile = fields_.profile();
        maps = fields_.maps();
        base = fields_.base_profile();
    }
    SummaryWindow window;
    if (known_) window.record = known_->state();
    write_summary(dir_, summarize_run(run_, sink_.columns(), profile, maps ? &*maps : nullptr,
                                      base ? &*base : nullptr, window));
    io::write_file_atomically((fs::path(dir_) / kPerformanceFile).string(),
                              performance_json(run_, engine_, result_.elapsed_s,
                                               result_.grain_steps_per_s, segments_so_far()));
}

} // namespace chuteflow::app
