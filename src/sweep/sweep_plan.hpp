#pragma once
// The points of a sweep: one run per (theta, H) of the grid, in its own directory named by
// its parameters, configured as the base file with the sweep's overrides and the point's
// angle and holdup.
#include "io/config.hpp"
#include "io/sweep_file.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace chuteflow::sweep {

inline constexpr const char* kSweepFile = "sweep.toml";
inline constexpr const char* kPhaseDiagramFile = "phase_diagram.csv";
inline constexpr const char* kScalingFile = "scaling.json";
inline constexpr const char* kPointLog = "run.log";

struct SweepPoint {
    double angle_deg = 0, mass_holdup = 0;
    std::string name;                   // e.g. theta33_H5
    std::vector<std::string> overrides; // the sweep's, then flow and run.threads
    io::Config config;                  // the base file read with the overrides
};

struct SweepPlan {
    io::SweepSpec spec; // threads_per_point resolved (>= 1)
    std::vector<SweepPoint> points;
    // Point directory: out_dir/name.
    std::string point_dir(const std::string& out_dir, const SweepPoint& p) const;
};

// Angles outer, holdups inner. Throws io::ConfigError when the base cannot be swept (its
// flow.particles or init.file fix N) or when a point's configuration is refused.
SweepPlan plan_sweep(io::SweepSpec spec, std::int64_t threads_per_point);

// Whether the point's directory holds its finished run.
bool point_finished(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir);

// The point's cost in grains x simulated time (N from its holdup and the channel): what
// the sweep's ETA weighs points by.
double point_work(const SweepPoint& point);

} // namespace chuteflow::sweep
