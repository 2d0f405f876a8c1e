#pragma once
// One point of a sweep, run in this process (by a local worker, an MPI rank or a SLURM
// array task), its log in the point's run.log.
#include "sweep/sweep_plan.hpp"

#include <atomic>
#include <string>

namespace chuteflow::sweep {

enum class PointOutcome { finished, already_finished, interrupted, failed };

struct PointResult {
    PointOutcome outcome = PointOutcome::failed;
    std::string message; // the error, for a failed point
    double elapsed_s = 0;
};

// Never throws: a refused or faulty point is `failed` with the error line (also in its
// run.log). A finished point is not run again; an interrupted one resumes.
PointResult run_point(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir,
                      const std::atomic<bool>* stop_requested);

} // namespace chuteflow::sweep
