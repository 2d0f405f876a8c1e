#pragma once
// A progress line on a stream (stderr): simulated time, throughput and ETA, at most about
// once a second. On a terminal the line is rewritten in place; elsewhere (CI, SLURM logs)
// each report is a plain line.
#include "core/observer.hpp"

#include <chrono>
#include <cstdint>
#include <ostream>

namespace chuteflow::app {

class ProgressReporter : public core::Observer {
public:
    ProgressReporter(std::ostream& out, bool terminal, std::uint64_t total_steps,
                     std::size_t grains, double interval_s = 1.0);
    void on_step(const core::StepView& view) override;
    // Ends the in-place line (a terminal) once the run is over.
    void finish(const core::StepView& view);
    double elapsed_s() const;

private:
    void report(const core::StepView& view);
    std::ostream& out_;
    bool terminal_;
    std::uint64_t total_;
    std::size_t grains_;
    double interval_s_;
    std::chrono::steady_clock::time_point start_, last_;
    std::uint64_t start_step_ = UINT64_MAX;
};

} // namespace chuteflow::app
