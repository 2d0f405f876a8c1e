#pragma once
// What a run cost: its segments (one per process that ran part of it), their wall and CPU
// time, written to performance.json.
#include "app/prepared_run.hpp"
#include "core/engine.hpp"
#include "io/checkpoint_file.hpp"

#include <string>
#include <vector>

namespace chuteflow::app {

// The process's CPU time so far, user and system, all threads (s).
double process_cpu_s();

// performance.json: the last segment's rate (elapsed_s and grain_steps_per_s of this
// process), the engine's counts, and every segment's cost.
std::string performance_json(const PreparedRun& run, const core::Engine& engine, double elapsed_s,
                             double grain_steps_per_s, const std::vector<io::RunSegment>& segments);

} // namespace chuteflow::app
