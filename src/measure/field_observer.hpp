#pragma once
// Feeds a FieldAccumulator every `sample_every` steps inside a time window [start, stop],
// with the grains and their contacts.
#include "core/observer.hpp"
#include "measure/field_accumulator.hpp"

#include <cstdint>

namespace chuteflow::measure {

class FieldObserver : public core::Observer {
public:
    FieldObserver(FieldAccumulator& fields, std::uint64_t sample_every, double start, double stop)
        : fields_(fields), every_(sample_every == 0 ? 1 : sample_every), start_(start),
          stop_(stop) {}
    void set_window(double start, double stop) {
        start_ = start;
        stop_ = stop;
    }
    double start() const { return start_; }
    double stop() const { return stop_; }
    bool reads_grains(std::uint64_t step) const override { return step % every_ == 0; }
    // The stress needs the contacts of each sample (recorded at every sample step, window or
    // not: the observer knows steps, not times; a cost of the sample steps only).
    bool reads_contacts(std::uint64_t step) const override { return reads_grains(step); }
    void on_step(const core::StepView& view) override {
        if (!reads_grains(view.step)) return;
        // Half a step of slack: sample times are whole multiples of dt.
        const double slack = 0.5 * view.dt;
        if (view.time + slack >= start_ && view.time - slack <= stop_)
            fields_.add_sample(view.particles, view.contacts);
    }

private:
    FieldAccumulator& fields_;
    std::uint64_t every_;
    double start_, stop_;
};

} // namespace chuteflow::measure
