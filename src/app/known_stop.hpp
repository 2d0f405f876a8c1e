#pragma once
// run.stop_when_known in a run: asks analysis/stop_rule.hpp after each sample, moves the
// field window to where saturation was seen, keeps the window's halves (the first as a copy
// of the window's sums at its midpoint, the second in an accumulator of its own) for the
// rule's regime check, and says where the run now ends.
#include "analysis/stop_rule.hpp"
#include "analysis/summary.hpp"
#include "app/prepared_run.hpp"
#include "io/checkpoint_file.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/field_observer.hpp"

#include <cstdint>

namespace chuteflow::app {

class KnownStop {
public:
    // `fields` and `window`: the run's field sums and the observer that feeds them.
    KnownStop(const PreparedRun& run, measure::FieldAccumulator& fields,
              measure::FieldObserver& window);
    KnownStop(const KnownStop&) = delete;
    KnownStop& operator=(const KnownStop&) = delete;

    // Feeds the second half of the window: one of the run's observers.
    core::Observer& observer() { return second_observer_; }

    // After the sample at `step` (its row the last of `timeseries`): the step the run now
    // ends at (`end_step` unless the rule moved it).
    std::uint64_t after_sample(std::uint64_t step, const analysis::Columns& timeseries,
                               std::uint64_t end_step);

    const analysis::StopState& state() const { return state_; }

    // What a checkpoint keeps (io/checkpoint_file.hpp writes it).
    using Saved = io::KnownStopState;
    Saved saved() const;
    void restore(Saved s);

private:
    std::uint64_t steps_of(double t) const;
    void start_second_half();
    analysis::WindowVerdict verdict(const analysis::Columns& timeseries) const;

    const PreparedRun& run_;
    measure::FieldAccumulator& fields_;
    measure::FieldObserver& window_;
    analysis::StopState state_;
    measure::FieldAccumulator::State first_half_; // no samples: not taken yet
    measure::FieldAccumulator second_half_;
    measure::FieldObserver second_observer_;
};

} // namespace chuteflow::app
