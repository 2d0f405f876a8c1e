#include "app/known_stop.hpp"

#include "app/run_directory.hpp"

#include <algorithm>
#include <cmath>

namespace chuteflow::app {

namespace {
SummaryWindow between(double start, std::optional<double> stop) {
    SummaryWindow w;
    w.start = start;
    w.stop = stop;
    return w;
}

analysis::EnergySeries series_of(const analysis::Columns& ts, std::size_t grains) {
    return {ts.at("t"), ts.at("kinetic_energy"), ts.at("vx_mean"), grains};
}
} // namespace

KnownStop::KnownStop(const PreparedRun& run, measure::FieldAccumulator& fields,
                     measure::FieldObserver& window)
    : run_(run), fields_(fields), window_(window),
      second_half_(run.params.channel, run.config.output.field_bin, run.params.threads,
                   run.temperature_block_samples),
      second_observer_(second_half_, run.sample_every, 1.0, 0.0) {} // an empty window

std::uint64_t KnownStop::steps_of(double t) const {
    return static_cast<std::uint64_t>(std::llround(t / run_.params.dt));
}

void KnownStop::start_second_half() {
    second_half_.reset();
    // From just after the midpoint (whose sample the first half holds) to the window's end.
    const double interval = static_cast<double>(run_.sample_every) * run_.params.dt;
    second_observer_.set_window(state_.midpoint() + 0.5 * interval, state_.window_end());
}

analysis::WindowVerdict KnownStop::verdict(const analysis::Columns& ts) const {
    const SummaryWindow whole = between(state_.saturated_at, std::nullopt);
    const analysis::FieldMaps maps = fields_.maps();
    const analysis::Profile base = fields_.base_profile();
    const analysis::Summary s = summarize_run(run_, ts, std::nullopt, &maps, &base, whole);
    measure::FieldAccumulator first(run_.params.channel, run_.config.output.field_bin,
                                    run_.params.threads, run_.temperature_block_samples);
    first.restore(first_half_);
    const auto half = [&](const measure::FieldAccumulator& f, SummaryWindow w) {
        const analysis::FieldMaps m = f.maps();
        const analysis::Profile b = f.base_profile();
        return summarize_run(run_, ts, std::nullopt, &m, &b, w);
    };
    const analysis::Summary first_summary =
        half(first, between(state_.saturated_at, state_.midpoint()));
    const analysis::Summary second_summary =
        half(second_half_, between(state_.midpoint(), std::nullopt));
    const auto label = [](const analysis::Summary& h) {
        return h.regime ? h.regime->label : std::string("?");
    };
    analysis::WindowEvidence e;
    e.window = state_.window_end() - state_.saturated_at;
    e.vx_mean = s.vx_mean;
    e.mu_b = s.mu_b;
    e.mu_w = s.mu_w;
    e.wall_weight_ratio = s.wall_weight_ratio;
    e.com_z = s.com_z;
    e.whole = s.regime ? &*s.regime : nullptr;
    const analysis::EnergySeries series = series_of(ts, run_.particles.size());
    const auto& t = ts.at("t");
    e.at_rest = analysis::at_rest_through(series, analysis::first_row_at(t, state_.saturated_at));
    e.first_half = label(first_summary);
    e.second_half = label(second_summary);
    e.vx_first_half = first_summary.vx_mean.value;
    e.vx_second_half = second_summary.vx_mean.value;
    e.vx_first_half_err = first_summary.vx_mean.error;
    e.vx_second_half_err = second_summary.vx_mean.error;
    e.vx_slope = analysis::window_drift(t, ts.at("vx_mean"), state_.saturated_at);
    e.tau = s.if_saturation_seen(s.fit.tau);
    return analysis::judge_window(e);
}

std::uint64_t KnownStop::after_sample(std::uint64_t step, const analysis::Columns& ts,
                                      std::uint64_t end_step) {
    const std::uint64_t cap = run_.total_steps;
    if (state_.done()) return end_step;
    if (!state_.averaging) {
        const bool test = step % (analysis::kSteadyTestEvery * run_.sample_every) == 0;
        if (test && analysis::look_for_saturation(state_, series_of(ts, run_.particles.size()))) {
            // The window starts here: its sums start over.
            fields_.reset();
            window_.set_window(state_.saturated_at, static_cast<double>(cap) * run_.params.dt);
            first_half_ = {};
            start_second_half();
            return std::min(cap, steps_of(state_.window_end()));
        }
    } else if (first_half_.samples == 0 && step >= steps_of(state_.midpoint())) {
        first_half_ = fields_.state();
    }
    if (state_.averaging && step >= steps_of(state_.window_end())) {
        const double start = state_.saturated_at;
        analysis::judge(state_, verdict(ts));
        if (state_.done()) return step;
        if (state_.saturated_at != start) {
            // Moved on: the second half is the window so far and the next one's first half.
            fields_.restore(second_half_.state());
            window_.set_window(state_.saturated_at, window_.stop());
        }
        // (Doubled: all of the window so far is the next one's first half.)
        first_half_ = fields_.state();
        start_second_half();
        end_step = std::min(cap, steps_of(state_.window_end()));
    }
    if (step >= cap) analysis::reach_cap(state_);
    return end_step;
}

KnownStop::Saved KnownStop::saved() const {
    return {state_, first_half_, second_half_.state()};
}

void KnownStop::restore(Saved s) {
    state_ = std::move(s.state);
    first_half_ = std::move(s.first_half);
    if (state_.averaging && !state_.done()) {
        second_observer_.set_window(0, 0);
        start_second_half();
        second_half_.restore(std::move(s.second_half));
    }
}

} // namespace chuteflow::app
