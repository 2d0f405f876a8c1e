#pragma once
// How many steps to take between two looks at a stop request, so that a look comes about
// every kTarget of wall time whatever a step costs (from 1e2 grains to 1e6, or a dt chosen
// tiny): the count adapts to the wall time the last batch took.
#include <algorithm>
#include <chrono>
#include <cstdint>

namespace chuteflow::app {

class StopPoll {
public:
    static constexpr double kTarget = 0.2; // seconds

    std::uint64_t steps() const { return steps_; }
    void start() { started_ = Clock::now(); }
    // After a batch of `steps`: the next batch's size, scaled towards kTarget (at most
    // doubled at a time, so that a batch slowed by a neighbour rebuild does not overshoot).
    void took(std::uint64_t steps) {
        const double s = std::chrono::duration<double>(Clock::now() - started_).count();
        const double per_step = s / static_cast<double>(std::max<std::uint64_t>(steps, 1));
        const double wanted = per_step > 0 ? kTarget / per_step : 2.0 * static_cast<double>(steps_);
        steps_ = static_cast<std::uint64_t>(
            std::clamp(wanted, 1.0, 2.0 * static_cast<double>(std::max(steps_, steps))));
    }

private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point started_{};
    std::uint64_t steps_ = 16;
};

} // namespace chuteflow::app
