#pragma once
// The sweep file of `chuteflow sweep` (DESIGN.md, "Sweep file"):
//   base = "run.toml"                          # relative to the sweep file
//   angles_deg = [30, 33, 36]                  # or { start = 0, stop = 50, step = 2 }
//   mass_holdups = [4, 8]                      # likewise
// and, beyond DESIGN.md:
//   threads_per_point = 1                      # 0 (default): chosen by the sweep
//   overrides = ["run.duration=300", ...]      # --set assignments applied to every point
//   scaling_angles_deg = [20, 90]              # the angles the velocity law is fitted over
//   chain = "ascending"                        # continuation: each holdup's angles in turn,
//                                              # each from its predecessor's final state
//                                              # ("none", "ascending", "descending", "both")
//   refine = { angle_step = 2, mass_holdups = [1, 2, 3] }  # adaptive refinement
//   points = [[34, 4]]                         # points beyond the grid (the refinement's)
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace chuteflow::io {

struct SweepSpec {
    std::string source; // the sweep file's path as given
    std::string base;   // absolute path of the base run configuration
    std::vector<double> angles_deg, mass_holdups;
    std::int64_t threads_per_point = 0;
    std::vector<std::string> overrides;
    double scaling_min_angle = 20.0, scaling_max_angle = 90.0; // analysis::kScaling*Angle
    std::string chain = "none";
    // A chained point's start: its predecessor's velocities as they are ("kept"), or scaled
    // by the paper's law from the predecessor's angle to its own ("paper_law";
    // analysis::paper_law_speed_ratio), so that it starts near its own V_L.
    std::string chain_velocity = "kept";
    // Adaptive refinement (sweep/refinement.hpp): bisect in angle down to refine_angle_step
    // (0: none) where neighbours' regimes differ, and between the holdups of
    // refine_mass_holdups (empty: the grid's only).
    double refine_angle_step = 0;
    std::vector<double> refine_mass_holdups;
    // Points beyond the grid, (angle_deg, mass_holdup): the refinement's, in the order added.
    std::vector<std::pair<double, double>> extra_points;
};

// Throws ConfigError naming the file and key.
SweepSpec load_sweep(const std::string& path);
SweepSpec parse_sweep(const std::string& text, const std::string& source_name,
                      const std::string& base_dir);

// The resolved sweep as TOML (explicit lists, absolute base): what a sweep directory keeps
// as sweep.toml, so that `analyze DIR` can plan it again.
std::string sweep_to_toml(const SweepSpec& spec);

} // namespace chuteflow::io
