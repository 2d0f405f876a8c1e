#pragma once
// Progress on a stream (stderr): simulated time, throughput and ETA. On a terminal, a bar
// rewritten in place about once a second; elsewhere (CI, SLURM logs, a sweep point's
// run.log) a plain line every kPlainInterval seconds.
#include "core/observer.hpp"

#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

namespace chuteflow::app {

// "42s", "3m05s", "1h20m": a duration for people (ETAs).
std::string duration_text(double seconds);
// "[#####-----...]": `fraction` (0..1) of a bar of `width` cells.
std::string progress_bar(double fraction, int width);

class ProgressReporter : public core::Observer {
public:
    ProgressReporter(std::ostream& out, bool terminal, std::uint64_t total_steps,
                     std::size_t grains);
    static constexpr double kTerminalInterval = 1.0, kPlainInterval = 30.0;
    void on_step(const core::StepView& view) override;
    bool reads_grains(std::uint64_t) const override { return false; } // time only
    // A line of its own between the progress lines (on a terminal over the bar, which the
    // next report draws again below it).
    void note(const std::string& line);
    // Ends the in-place line (a terminal) once the run is over.
    void finish(const core::StepView& view);
    double elapsed_s() const;
    // A run that stops by itself moves its end (a stop rule's window): the line and its ETA
    // then count to the end planned now (which a window that doubles moves again).
    void set_end(std::uint64_t step) { total_ = step; }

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
