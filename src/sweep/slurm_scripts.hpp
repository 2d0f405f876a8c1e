#pragma once
// `chuteflow sweep --emit-slurm`: a SLURM job array with one task per point, the
// aggregation job that runs after it, and submit.sh chaining the two.
#include "sweep/sweep_plan.hpp"

#include <string>

namespace chuteflow::sweep {

// Writes sweep.slurm, aggregate.slurm and submit.sh into out_dir (which holds sweep.toml).
// `executable` and out_dir are written as absolute paths.
void write_slurm_scripts(const SweepPlan& plan, const std::string& out_dir,
                         const std::string& executable);

} // namespace chuteflow::sweep
