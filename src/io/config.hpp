#pragma once
// The run configuration (DESIGN.md, "Configuration"): parsing, --set overrides, validation
// and the resolved config.toml. Every key is optional; the defaults are the paper's.
#include "core/time_step.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace chuteflow::io {

// One line naming the key (or file and line) and what is wrong with it.
class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Config {
    struct Geometry {
        double length = 20.0;
        double width = 68.0;
        bool periodic_y = false;
    } geometry;
    struct Flow {
        double angle_deg = 33.0;
        std::optional<double> mass_holdup; // neither given (and no init file): 5
        std::optional<std::int64_t> particles;
    } flow;
    struct Grains {
        double diameter = 1.0;
        double polydispersity = 0.0;
    } grains;
    struct Contact {
        std::string law = "linear"; // or "hertz"
        // Each law's own keys, filled in with their defaults for the law in use once parsed
        // (kLinear..., kHertz...); the other law's keys are refused.
        std::optional<double> stiffness;                  // linear
        std::optional<double> tangential_stiffness_ratio; // linear (Mindlin fixes it for hertz)
        std::optional<double> youngs_modulus;             // hertz
        std::optional<double> poisson_ratio;              // hertz
        // hertz: the impact speed at which a collision rebounds with the materials' e (the
        // viscoelastic damping); absent: e at every impact speed (Tsuji's damping)
        std::optional<double> restitution_speed;
        double restitution = 0.972;
        double friction = 0.33;
        double tangential_damping_ratio = 0.0;
        double rolling_friction = 0.0; // mu_r of the rolling couple (0: none)
    } contact;
    struct Base {
        std::string kind = "flat";            // or "bumpy"
        std::optional<double> grain_diameter; // bumpy: the glued grains' (default grains.diameter)
    } base;
    struct Wall {
        double restitution = 0.8;
        double friction = 0.596;
        double rolling_friction = 0.0;
    } wall;
    struct Run {
        double duration = 2000.0;
        double dt = 0.0; // 0: automatic
        // ext: the automatic dt resolves the shortest binary contact with this many steps
        // (core/time_step.hpp; at least kMinStepsPerContact); an explicit dt ignores it.
        double steps_per_contact = core::kAutoStepsPerContact;
        double skin = 0.0; // Verlet skin (D); 0: automatic (core/skin_choice.hpp)
        std::int64_t seed = 1;
        std::int64_t threads = 0; // 0: all cores
        bool stop_when_steady = false;
        // ext: stop when the answers are known (analysis/stop_rule.hpp); run.duration the cap.
        bool stop_when_known = false;
    } run;
    struct Init {
        std::string file; // absolute once loaded
        double temperature = 0.1;
        std::string packing = "lattice"; // without a file: "lattice" or "random"
        // ext: the init file's velocities and spins multiplied by this (a chained sweep point
        // started near its predicted speed; sweep/sweep_plan.hpp). Only with a file.
        double velocity_scale = 1.0;
    } init;
    struct Output {
        double sample_interval = 0.1;
        double field_window = 500.0;
        double field_bin = 1.0;
        // ext: the temperature's block (see measure/field_accumulator.hpp): motions of the
        // mean slower than this are mean flow, not agitation.
        double temperature_window = 5.0;
        double snapshot_interval = 0.0;
        // ext: a frame of the x-averaged maps of one sample every this, in the averaging
        // window (frames.bin; 0: none).
        double frame_interval = 0.0;
        double checkpoint_interval = 100.0;
    } output;
};

inline constexpr double kDefaultMassHoldup = 5.0;
inline constexpr double kLinearStiffness = 2.0e5;
inline constexpr double kLinearTangentialStiffnessRatio = 2.0 / 7.0;
// A softened material (glass would be E ~ 5e9 mg/D^2 for 1 mm beads): the Hertz stiffness
// 2 E* sqrt(R* d) of two grains meeting at 1 sqrt(gD) is then 2.4e5 mg/D at the largest
// overlap, about the linear law's, so both laws run at a similar time step.
inline constexpr double kHertzYoungsModulus = 1.0e7;
inline constexpr double kHertzPoissonRatio = 0.3;

// Parses TOML text; relative init.file paths are taken relative to `base_dir`.
// `overrides` are "section.key=value" assignments applied on top (values in TOML syntax;
// a bare word is taken as a string). Throws ConfigError.
Config parse_config(const std::string& text, const std::string& source_name,
                    const std::string& base_dir, const std::vector<std::string>& overrides = {});
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The whole configuration as TOML, every key written (flow: the key that was given, the
// other as a comment line taken from `derived_comment`).
std::string to_toml(const Config& config, const std::string& derived_comment = {});

} // namespace chuteflow::io
