#include "sweep/sweep_progress.hpp"

#include "app/progress.hpp"

#include <fmt/format.h>

#include <numeric>

namespace chuteflow::sweep {

namespace {
double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

SweepProgress::SweepProgress(std::ostream* out, bool terminal, std::size_t total,
                             std::vector<double> work)
    : out_(out), terminal_(terminal), total_(total), work_(std::move(work)),
      total_work_(std::accumulate(work_.begin(), work_.end(), 0.0)),
      start_(std::chrono::steady_clock::now()), last_report_(start_) {
    if (out_) *out_ << fmt::format("chuteflow sweep: {} points to run\n", total_);
}

std::string SweepProgress::status(std::size_t running) const {
    std::string eta = "ETA after the first point";
    // Work is counted to each point's cap (run.duration): a point that stopped when steady
    // is credited its whole cap, so the rate is the cap's work per wall second, and the ETA
    // assumes that the points left stop, on average, as early as the finished ones did.
    if (done_work_ > 0) {
        const double rate = done_work_ / since(start_);
        eta = "ETA " + app::duration_text((total_work_ - done_work_ - dropped_work_) / rate);
    }
    return fmt::format("{}/{} points, {} running, {}", ended_, total_, running, eta);
}

void SweepProgress::tick(std::size_t running) {
    if (!out_) return;
    const double interval = terminal_ ? 1.0 : 60.0;
    if (since(last_report_) < interval) return;
    last_report_ = std::chrono::steady_clock::now();
    if (terminal_) {
        const double fraction = total_work_ > 0 ? done_work_ / total_work_ : 0.0;
        *out_ << '\r' << app::progress_bar(fraction, 30) << ' ' << status(running) << "\x1b[K"
              << std::flush;
    } else {
        *out_ << "chuteflow sweep: " << status(running) << '\n' << std::flush;
    }
}

std::size_t SweepProgress::add(double work) {
    ++total_;
    total_work_ += work;
    work_.push_back(work);
    return work_.size() - 1;
}

void SweepProgress::done(std::size_t k, const std::string& name, const std::string& what,
                         std::size_t running, bool finished) {
    ++ended_;
    (finished ? done_work_ : dropped_work_) += work_[k];
    if (!out_) return;
    *out_ << fmt::format("{}chuteflow sweep: {} {} ({})\n", terminal_ ? "\r\x1b[K" : "", name, what,
                         status(running))
          << std::flush;
    last_report_ = std::chrono::steady_clock::now();
}

void SweepProgress::finish() {
    if (out_ && terminal_) *out_ << "\r\x1b[K" << std::flush;
}

} // namespace chuteflow::sweep
