#pragma once
// The points of a sweep: one run per (theta, H) of the grid, in its own directory named by
// its parameters, configured as the base file with the sweep's overrides and the point's
// angle and holdup.
#include "io/config.hpp"
#include "io/sweep_file.hpp"

#include <cstdint>
#include <optional>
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
    // Continuation (the sweep's `chain`): the point whose final state this one starts from,
    // as an index into the plan's points; none for a start from the lattice.
    std::optional<std::size_t> predecessor;
    bool descending = false; // of a descending chain (named theta<angle>_H<holdup>_down)
};

struct SweepPlan {
    io::SweepSpec spec; // threads_per_point resolved (>= 1)
    std::vector<SweepPoint> points;
    // Point directory: out_dir/name.
    std::string point_dir(const std::string& out_dir, const SweepPoint& p) const;
    // What the point runs: its configuration, or for a chained point the same with the
    // grains of its predecessor's final state (init.file = its kInitialState, the holdup
    // then following from the file).
    io::Config run_config(const std::string& out_dir, const SweepPoint& p) const;
    // The points in groups that must run in order, each in its order: a holdup's chain (an
    // ascending and the descending one that continues it), or each point alone without a chain.
    std::vector<std::vector<std::size_t>> groups() const;
};

// A chained point's initial grains: a copy of its predecessor's kFinalState.
inline constexpr const char* kInitialState = "initial_state.csv";
// A finished point's final grains as an init file (exported from its final checkpoint), kept
// so that its chain can continue from its committed files when the checkpoints are gone.
inline constexpr const char* kFinalState = "final_state.csv";

// Angles outer, holdups inner; with a chain, each holdup's angles in ascending order are linked
// (`ascending`, `both`), and `descending` points (`both`: continuing from the highest angle's
// ascending point) follow. Throws io::ConfigError when the base cannot be swept (its
// flow.particles or init.file fix N) or when a point's configuration is refused.
SweepPlan plan_sweep(io::SweepSpec spec, std::int64_t threads_per_point);

// Whether the point's directory holds its finished run.
bool point_finished(const SweepPlan& plan, const SweepPoint& point, const std::string& out_dir);

// The point's cost in grains x simulated time (N from its holdup and the channel): what
// the sweep's ETA weighs points by.
double point_work(const SweepPoint& point);

} // namespace chuteflow::sweep
