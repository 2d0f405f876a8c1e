#include "app/progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace chuteflow::app {

std::string duration_text(double s) {
    if (s < 60) return fmt::format("{:.0f}s", s);
    if (s < 3600) return fmt::format("{:.0f}m{:02.0f}s", std::floor(s / 60), std::fmod(s, 60));
    return fmt::format("{:.0f}h{:02.0f}m", std::floor(s / 3600), std::fmod(s / 60, 60));
}

std::string progress_bar(double fraction, int width) {
    const int filled = std::clamp(static_cast<int>(fraction * width), 0, width);
    // Appended in place: GCC 12 warns (-Wrestrict, a false positive) on the concatenation.
    std::string bar(1, '[');
    bar.append(filled, '#').append(width - filled, '-').push_back(']');
    return bar;
}

ProgressReporter::ProgressReporter(std::ostream& out, bool terminal, std::uint64_t total_steps,
                                   std::size_t grains)
    : out_(out), terminal_(terminal), total_(total_steps), grains_(grains),
      interval_s_(terminal ? kTerminalInterval : kPlainInterval),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double ProgressReporter::elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressReporter::on_step(const core::StepView& view) {
    if (start_step_ == UINT64_MAX) start_step_ = view.step - 1;
    if (view.step % 64 != 0) return; // reading the clock every step would cost
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
    last_ = now;
    report(view);
}

void ProgressReporter::report(const core::StepView& view) {
    const double elapsed = elapsed_s();
    const double done = static_cast<double>(view.step - start_step_);
    const double rate = elapsed > 0 ? done * static_cast<double>(grains_) / elapsed : 0.0;
    const double left = static_cast<double>(total_ - view.step);
    const double eta = done > 0 ? left * elapsed / done : 0.0;
    const double fraction =
        total_ > 0 ? static_cast<double>(view.step) / static_cast<double>(total_) : 1.0;
    const std::string line = fmt::format(
        "t = {:.2f} / {:.2f} ({:5.1f}%)  {:.3g} grain-steps/s  ETA {}", view.time,
        static_cast<double>(total_) * view.dt, 100.0 * fraction, rate, duration_text(eta));
    if (terminal_) {
        out_ << '\r' << progress_bar(fraction, 24) << ' ' << line << "\x1b[K" << std::flush;
    } else
        out_ << line << '\n' << std::flush;
}

void ProgressReporter::note(const std::string& line) {
    if (terminal_) out_ << '\r';
    out_ << line << (terminal_ ? "\x1b[K\n" : "\n") << std::flush;
}

void ProgressReporter::finish(const core::StepView& view) {
    report(view);
    if (terminal_) out_ << '\n' << std::flush;
}

} // namespace chuteflow::app
