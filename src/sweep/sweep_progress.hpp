#pragma once
// Progress of a sweep: points done / total and an ETA from the work (grains x simulated
// time) finished so far; a bar redrawn in place on a terminal, plain lines otherwise (CI,
// SLURM logs): one per finished point and one a minute.
#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace chuteflow::sweep {

class SweepProgress {
public:
    SweepProgress(std::ostream* out, bool terminal, std::size_t total, std::vector<double> work);
    void tick(std::size_t running);
    // One more point to run, of this work (a refinement's, added while others run); its k.
    std::size_t add(double work);
    // Point k (of the work vector) ended; `what` says how. Only a point that `finished` counts
    // towards the rate behind the ETA; one that did not (interrupted, failed, or finished by an
    // earlier invocation) is taken out of the work left without counting.
    void done(std::size_t k, const std::string& name, const std::string& what, std::size_t running,
              bool finished);
    void finish();

private:
    std::string status(std::size_t running) const;
    std::ostream* out_;
    bool terminal_;
    std::size_t total_, ended_ = 0;
    std::vector<double> work_;
    double total_work_ = 0, done_work_ = 0, dropped_work_ = 0;
    std::chrono::steady_clock::time_point start_, last_report_;
};

} // namespace chuteflow::sweep
