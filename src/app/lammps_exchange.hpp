#pragma once
// A point taken to LAMMPS and brought back (docs/lammps.md).
//   chuteflow export lammps CONFIG|RUN DIR [--from RUN] [--set k=v]: DIR/in.chute, data.chute and
//     chuteflow.toml (the point's resolved configuration), to run as `lmp -in in.chute` (or
//     under mpirun) in DIR;
//   chuteflow import lammps DIR RUN: what that run wrote (all of it, or up to where it
//     stopped) as a chuteflow run directory: config.toml, timeseries.csv, fields, profile,
//     summary.json, so that analyze and report work on it as on chuteflow's own.
#include "app/prepared_run.hpp"

#include <cstddef>
#include <string>

namespace chuteflow::app {

struct LammpsExportOptions {
    std::string config_path; // a configuration file, or a run directory (its config, from_run)
    std::vector<std::string> overrides;
    std::string dir;
    std::string from_run;     // a run directory whose latest checkpoint's grains start it
    double dump_interval = 0; // between the window's dumps (0: output.sample_interval)
};

struct LammpsExported {
    std::size_t grains = 0, glued = 0;
    std::uint64_t steps = 0;
    double dump_bytes = 0; // an estimate of the window's dump file
};

// Throws io::ConfigError naming what cannot be exported; writes nothing then.
LammpsExported export_lammps(const LammpsExportOptions& options);

struct LammpsImported {
    std::size_t rows = 0, snapshots = 0;
    double t_end = 0;
    bool complete = false; // the run reached run.duration
};

// Throws std::runtime_error (io::ConfigError for the configuration) naming the file at fault.
LammpsImported import_lammps(const std::string& lammps_dir, const std::string& run_dir);

} // namespace chuteflow::app
