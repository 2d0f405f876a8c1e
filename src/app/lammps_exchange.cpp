#include "app/lammps_exchange.hpp"

#include "app/build_provenance.hpp"
#include "app/export_state.hpp"
#include "app/run_directory.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/lammps_input.hpp"
#include "io/lammps_output.hpp"
#include "io/run_files.hpp"
#include "io/whole_file.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/timeseries_observer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kExportedState = "initial_state.csv";
constexpr const char* kSlurmScript = "lammps.slurm";

// The dump interval in steps, as the export wrote it into in.chute ("dump grains grains
// custom K dump.chute ...").
std::uint64_t dump_every(const fs::path& input) {
    std::istringstream s(io::read_required_file(input.string()));
    std::string line;
    while (std::getline(s, line)) {
        std::istringstream w(line);
        std::string a, b, c, d;
        std::uint64_t every = 0;
        if (w >> a >> b >> c >> d >> every && a == "dump" && b == "grains" && d == "custom")
            return every;
    }
    throw std::runtime_error(input.string() + ": no 'dump grains' line (not an export's input)");
}

// median_z from the counts of grains below z_k = (k + 1) * spacing, interpolated linearly
// between levels; NaN past the last.
double median_from_levels(const std::vector<double>& below, std::size_t grains) {
    const double half = 0.5 * static_cast<double>(grains);
    double previous = 0.0;
    for (std::size_t k = 0; k < below.size(); ++k) {
        if (below[k] >= half) {
            const double z0 = static_cast<double>(k) * io::kLevelSpacing;
            const double f = below[k] > previous ? (half - previous) / (below[k] - previous) : 0.0;
            return z0 + f * io::kLevelSpacing;
        }
        previous = below[k];
    }
    return std::nan("");
}

} // namespace

LammpsExported export_lammps(const LammpsExportOptions& options) {
    // A run directory in place of the configuration: its configuration, from its latest
    // checkpoint's grains (DESIGN.md: CONFIG|RUN_DIR).
    LammpsExportOptions o = options;
    std::error_code ec;
    if (fs::is_directory(o.config_path, ec)) {
        if (o.from_run.empty()) o.from_run = o.config_path;
        o.config_path = (fs::path(o.config_path) / kConfigFile).string();
    }
    io::Config c = io::load_config(o.config_path, o.overrides);
    io::check_lammps_exportable(c);
    const fs::path dir(o.dir);
    fs::create_directories(dir);
    if (!o.from_run.empty()) {
        // The developed state, as an init file beside the input (the import prepares the
        // run from it too).
        const fs::path state = fs::absolute(dir / kExportedState);
        export_state(o.from_run, state.string());
        c.init.file = state.lexically_normal().string();
        c.flow.mass_holdup.reset();
        c.flow.particles.reset();
    }
    // LAMMPS runs to run.duration; the import averages the last output.field_window.
    c.run.stop_when_known = false;
    c.run.stop_when_steady = false;
    const PreparedRun run = prepare_run(c);
    io::LammpsRun plan;
    plan.total_steps = run.total_steps;
    plan.sample_every = run.sample_every;
    const double interval = o.dump_interval > 0 ? o.dump_interval : c.output.sample_interval;
    plan.dump_every =
        run.sample_every *
        std::max<std::uint64_t>(
            1, static_cast<std::uint64_t>(std::llround(
                   interval / (static_cast<double>(run.sample_every) * run.params.dt))));
    const auto window = static_cast<std::uint64_t>(
        std::llround(std::min(c.output.field_window, c.run.duration) / run.params.dt));
    // The dumps start at the window's first multiple of the dump interval.
    const std::uint64_t first = run.total_steps - std::min(window, run.total_steps);
    plan.window_start = (first + plan.dump_every - 1) / plan.dump_every * plan.dump_every;
    plan.window_start = std::min(plan.window_start, run.total_steps);
    plan.mass_holdup = run.mass_holdup;
    const Provenance& p = build_provenance();
    const std::string header = fmt::format(
        "# Written by `chuteflow export lammps` (chuteflow {} commit {}) from {}.\n"
        "# {} grains, theta = {} deg, {} steps of {:.6g}; chuteflow.toml is the point's "
        "resolved configuration.\n"
        "# Run in this directory:  lmp -in in.chute   (or: mpirun -np P lmp -in in.chute)\n"
        "# then:                   chuteflow import lammps THIS_DIR RUN_DIR\n"
        "# Units: D = 1, g = 1, grain mass 1 (density 6/pi); lj units, times in sqrt(D/g).\n\n",
        p.version, p.commit, o.config_path, run.particles.size(), c.flow.angle_deg, run.total_steps,
        run.params.dt);
    io::write_file_atomically((dir / io::kLammpsInput).string(),
                              io::lammps_input(run.config, run.params, plan, header));
    io::write_file_atomically((dir / io::kLammpsData).string(),
                              io::lammps_data(run.params, run.particles));
    io::write_file_atomically((dir / io::kLammpsConfig).string(),
                              io::to_toml(run.config, run.derived_comment));
    io::write_file_atomically((dir / kSlurmScript).string(),
                              "#!/bin/bash\n"
                              "# LAMMPS under MPI on a SLURM allocation: `sbatch lammps.slurm` "
                              "here (size the allocation and the time to the point).\n"
                              "#SBATCH --job-name=chuteflow-lammps\n"
                              "#SBATCH --nodes=1\n"
                              "#SBATCH --ntasks-per-node=32\n"
                              "#SBATCH --time=24:00:00\n"
                              "cd \"$SLURM_SUBMIT_DIR\"\n"
                              "srun lmp -in in.chute -log log.lammps\n");
    LammpsExported e;
    e.grains = run.particles.size();
    e.glued = run.params.base.x.size();
    e.steps = run.total_steps;
    // ~11 numbers of ~12 characters a grain a snapshot.
    e.dump_bytes = 130.0 * static_cast<double>(e.grains) *
                   static_cast<double>((run.total_steps - plan.window_start) / plan.dump_every + 1);
    return e;
}

LammpsImported import_lammps(const std::string& lammps_dir, const std::string& run_dir) {
    const fs::path from(lammps_dir), to(run_dir);
    if (!fs::exists(from / io::kLammpsConfig))
        throw std::runtime_error(lammps_dir + ": no " + io::kLammpsConfig +
                                 " (not a directory `chuteflow export lammps` wrote)");
    io::Config c = io::load_config((from / io::kLammpsConfig).string());
    const PreparedRun run = prepare_run(c);
    const std::size_t grains = run.particles.size();
    const double dt = run.params.dt;
    const std::size_t walls = c.geometry.periodic_y ? 1 : 3;
    const bool glued = !run.params.base.empty();
    const io::StepTable state = io::read_ave_time((from / io::kLammpsState).string(), 4);
    const io::StepTable loads =
        io::read_ave_time((from / io::kLammpsLoads).string(), 3 * walls + (glued ? 3 : 0));
    const io::StepTable levels =
        io::read_ave_time((from / io::kLammpsLevels).string(), io::level_count(run.mass_holdup));
    const std::uint64_t every = dump_every(from / io::kLammpsInput);

    // The window's snapshots: the fields, each one's exact median height, the last one's map.
    measure::FieldAccumulator fields(
        run.params.channel, c.output.field_bin, 1,
        std::max<std::size_t>(
            1, static_cast<std::size_t>(
                   std::llround(c.output.temperature_window / (static_cast<double>(every) * dt)))));
    std::map<std::uint64_t, double> median, core_y;
    std::optional<core::Particles> last;
    LammpsImported r;
    if (fs::exists(from / io::kLammpsDump))
        io::for_each_dump_snapshot(
            (from / io::kLammpsDump).string(), [&](const io::DumpSnapshot& s) {
                if (s.grains.size() != grains)
                    throw std::runtime_error(fmt::format(
                        "{}: {} grains at step {}, the export had {}",
                        (from / io::kLammpsDump).string(), s.grains.size(), s.step, grains));
                fields.add_sample(s.grains);
                const measure::TimeseriesRow row =
                    measure::sample_state(s.grains, run.params.channel, 0.0);
                median[s.step] = row.median_z;
                core_y[s.step] = row.core_y;
                last = s.grains;
                ++r.snapshots;
            });

    fs::create_directories(to);
    std::vector<std::vector<double>> rows;
    for (const auto& [step, s] : state) {
        const auto l = loads.find(step);
        const auto h = levels.find(step);
        if (l == loads.end() || h == levels.end()) continue; // the interval not yet averaged
        const auto m = median.find(step);
        const double z50 = m != median.end() ? m->second : median_from_levels(h->second, grains);
        if (!std::isfinite(z50))
            throw std::runtime_error(
                fmt::format("{}: at step {} half the grains lie above the highest level counted",
                            (from / io::kLammpsLevels).string(), step));
        // Loads on the grains (LAMMPS) into loads on the boundaries (chuteflow): minus.
        // The glued grains' share is already the grains' force on them.
        const std::vector<double>& f = l->second;
        core::Vec3 base{-f[0], -f[1], -f[2]};
        if (glued) base += core::Vec3{f[3 * walls], f[3 * walls + 1], f[3 * walls + 2]};
        core::Vec3 left{}, right{};
        if (walls == 3) {
            left = {-f[3], -f[4], -f[5]};
            right = {-f[6], -f[7], -f[8]};
        }
        const core::Vec3 w = left + right;
        // The core's position is known at the dumps: the latest one's holds until the next
        // (com_y before the first).
        const auto dump = core_y.upper_bound(step);
        const double core = dump == core_y.begin() ? s[3] : std::prev(dump)->second;
        rows.push_back({static_cast<double>(step) * dt, s[0], s[1], s[2], z50, s[3], base.x, base.y,
                        base.z, w.x, w.y, w.z, right.y - left.y, core});
    }
    if (rows.empty())
        throw std::runtime_error(lammps_dir + ": the LAMMPS run wrote no whole sample yet");
    r.rows = rows.size();
    r.t_end = rows.back()[0];
    r.complete = std::llround(r.t_end / dt) >= static_cast<long long>(run.total_steps);
    // An interrupted run is analysed as the run it was: as long as it went.
    if (!r.complete) c.run.duration = r.t_end;
    io::write_file_atomically((to / kConfigFile).string(),
                              io::to_toml(c, run.derived_comment) +
                                  fmt::format("\n# imported from the LAMMPS run in {}\n",
                                              fs::absolute(from).lexically_normal().string()) +
                                  io::provenance_comment(build_provenance()));
    {
        io::CsvWriter ts((to / kTimeseriesFile).string(), kTimeseriesColumns);
        for (const auto& row : rows) ts.row(row);
        ts.flush();
    }
    if (r.snapshots > 0) {
        write_fields(run_dir, fields);
        measure::FieldAccumulator now(run.params.channel, c.output.field_bin, 1);
        now.add_sample(*last);
        io::write_file_atomically((to / kFinalMapFile).string(), io::fields_csv(now.maps()));
    }
    analyze_run_directory(run_dir);
    return r;
}

} // namespace chuteflow::app
