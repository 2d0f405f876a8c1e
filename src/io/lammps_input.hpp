#pragma once
// A chuteflow point as a LAMMPS run (GRANULAR package): the input script and data file that
// `chuteflow export lammps` writes, with the same physics (docs/lammps.md): the channel,
// gravity at theta, the grains and glued base grains, the linear spring-dashpot law in
// `pair_style granular` and `fix wall/gran granular` (never the classic wall form: its
// tangential stiffness is scaled by the contact radius), the same dt; and the outputs
// `chuteflow import lammps` reads back (lammps_output.hpp).
#include "core/engine.hpp"
#include "core/particles.hpp"
#include "io/config.hpp"

#include <cstdint>
#include <string>

namespace chuteflow::io {

// The files the input writes, in the directory it runs in.
inline constexpr const char* kLammpsInput = "in.chute";
inline constexpr const char* kLammpsData = "data.chute";
inline constexpr const char* kLammpsConfig = "chuteflow.toml"; // the point's resolved config
inline constexpr const char* kLammpsState = "state.txt";       // per sample: V, KE, com
inline constexpr const char* kLammpsLoads = "loads.txt";       // per sample: boundary loads
inline constexpr const char* kLammpsLevels = "levels.txt";     // per sample: grains below z_k
inline constexpr const char* kLammpsDump = "dump.chute";       // the window's grains

// The spacing of the heights z_k at which the grains below are counted each sample (for
// median_z outside the dumps), and their number.
inline constexpr double kLevelSpacing = 0.5;
std::size_t level_count(double mass_holdup);

struct LammpsRun {
    std::uint64_t total_steps = 0;  // the run's (run.duration / dt)
    std::uint64_t sample_every = 0; // steps between rows of state/loads/levels
    std::uint64_t window_start = 0; // first step of the dumps
    std::uint64_t dump_every = 0;   // steps between dumps (a multiple of sample_every)
    double mass_holdup = 0;
};

// Throws ConfigError for a configuration LAMMPS cannot run with the same physics: the Hertz
// law (LAMMPS' damping of it is not chuteflow's), polydisperse grains (one damping
// coefficient per pair of types: e would vary with the pair's masses).
void check_lammps_exportable(const Config& config);

// The input script; `header` goes first as comment lines (provenance, how to run it).
std::string lammps_input(const Config& config, const core::EngineParams& params,
                         const LammpsRun& run, const std::string& header);
// The data file: the grains (type 1; positions wrapped into the box) and the glued base
// grains (type 2, frozen), velocities and spins.
std::string lammps_data(const core::EngineParams& params, const core::Particles& grains);

} // namespace chuteflow::io
