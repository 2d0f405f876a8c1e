// Sweeps: the sweep file, the grid's run directories, resumption, MPI and SLURM.
#include "io/config.hpp"
#include "io/sweep_file.hpp"
#include "process.hpp"
#include "sweep/local_pool.hpp"
#include "sweep/phase_diagram.hpp"
#include "sweep/sweep_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace chuteflow;

namespace {

using chuteflow::testing::count;
using chuteflow::testing::Result;
using chuteflow::testing::slurp;

Result sh(const std::string& cmd) {
    return chuteflow::testing::shell(cmd);
}

// A row of phase_diagram.csv, cell by cell.
std::vector<std::string> cells_of(const std::string& row) {
    std::vector<std::string> cells;
    std::stringstream cs(row);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    return cells;
}

// A fresh folder with a small base run (6 x 8 channel, 3 sqrt(D/g)) and a 2 x 2 sweep.
fs::path make_sweep(const std::string& name, double duration = 3.0) {
    const fs::path dir = fs::temp_directory_path() / ("chuteflow_sweep_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.toml")
        << "[geometry]\nlength = 6\nwidth = 8\n[run]\nduration = " << duration
        << "\n[output]\nfield_window = 2\nfield_bin = 0.5\n"
           "checkpoint_interval = 1\n";
    std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\nangles_deg = [25, 40]\n"
                                         "mass_holdups = { start = 2, stop = 4, step = 2 }\n";
    return dir;
}

std::string sweep_cmd(const fs::path& dir, const std::string& out, const std::string& extra = "") {
    return std::string(CHUTEFLOW_BINARY) + " sweep " + (dir / "sweep.toml").string() + " --out " +
           (dir / out).string() + " " + extra;
}

// The same sweep under `mpirun -np 2`. OpenMPI refuses root without the first two; its own
// allocations are not ours to leak-check.
std::string mpi_sweep_cmd(const fs::path& dir, const std::string& out) {
    return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
           "ASAN_OPTIONS=detect_leaks=0 mpirun -np 2 --oversubscribe " +
           sweep_cmd(dir, out);
}

} // namespace

TEST(SweepFile, RangesIncludeTheirEndsExactly) {
    const fs::path dir = make_sweep("ranges");
    const auto s = io::parse_sweep("base = \"base.toml\"\nangles_deg = { start = 0, stop = 50, "
                                   "step = 2 }\nmass_holdups = { start = 0.1, stop = 0.7, step "
                                   "= 0.1 }\n",
                                   "s.toml", dir.string());
    ASSERT_EQ(s.angles_deg.size(), 26u);
    EXPECT_EQ(s.angles_deg.back(), 50.0);
    ASSERT_EQ(s.mass_holdups.size(), 7u);
    EXPECT_NEAR(s.mass_holdups.back(), 0.7, 1e-12);
    EXPECT_EQ(s.base, (dir / "base.toml").string());
}

TEST(SweepFile, RefusalsNameTheKey) {
    const fs::path dir = make_sweep("refusals");
    const auto error = [&](const std::string& text) {
        try {
            io::parse_sweep(text, "s.toml", dir.string());
        } catch (const io::ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string ok_lists = "angles_deg = [30]\nmass_holdups = [4]\n";
    EXPECT_EQ(error(ok_lists), "s.toml: base: missing (a run configuration file)");
    EXPECT_EQ(error("base = \"nope.toml\"\n" + ok_lists),
              "s.toml: base: " + (dir / "nope.toml").string() + " does not exist");
    // A name longer than the system allows (found by fuzzing): refused the same way.
    const std::string long_name(5000, 'b');
    EXPECT_EQ(error("base = \"" + long_name + "\"\n" + ok_lists),
              "s.toml: base: " + (dir / long_name).string() +
                  " cannot be read: File name too long");
    EXPECT_EQ(error("base = \"base.toml\"\nangles = [30]\n" + ok_lists),
              "s.toml: angles: unknown key (base, angles_deg, mass_holdups, threads_per_point, "
              "overrides, scaling_angles_deg, chain, chain_velocity, refine, points)");
    EXPECT_EQ(error("base = \"base.toml\"\nchain = \"up\"\n" + ok_lists),
              "s.toml: chain: must be \"none\", \"ascending\", \"descending\" or \"both\"");
    EXPECT_EQ(error("base = \"base.toml\"\nchain_velocity = \"law\"\n" + ok_lists),
              "s.toml: chain_velocity: must be \"kept\" or \"paper_law\"");
    EXPECT_EQ(error("base = \"base.toml\"\nrefine = { angle_step = 0 }\n" + ok_lists),
              "s.toml: refine.angle_step: must be positive");
    EXPECT_EQ(error("base = \"base.toml\"\npoints = [[30]]\n" + ok_lists),
              "s.toml: points: must be a list of [angle_deg, mass_holdup]");
    EXPECT_EQ(error("base = \"base.toml\"\nscaling_angles_deg = [40, 20]\n" + ok_lists),
              "s.toml: scaling_angles_deg: must be [lowest, highest] in degrees");
    EXPECT_EQ(error("base = \"base.toml\"\nangles_deg = [95]\nmass_holdups = [4]\n"),
              "s.toml: angles_deg: 95 is not in [0, 90)");
    EXPECT_EQ(error("base = \"base.toml\"\nangles_deg = { start = 0, stop = 10, step = 0 }\n"
                    "mass_holdups = [4]\n"),
              "s.toml: angles_deg.step: must be positive");
    EXPECT_EQ(error("base = \"base.toml\"\nangles_deg = []\nmass_holdups = [4]\n"),
              "s.toml: angles_deg: is empty");
    EXPECT_EQ(error("base = \"base.toml\"\nangles_deg = [30, 30]\nmass_holdups = [4]\n"),
              "s.toml: angles_deg: 30 appears twice");
    EXPECT_EQ(error("base = \"base.toml\"\nangles_deg = [30]\nmass_holdups = [\"4\"]\n"),
              "s.toml: mass_holdups: must be a number");
}

TEST(Sweep, BaseWithAFixedGrainCountIsRefusedBeforeAnythingRuns) {
    const fs::path dir = make_sweep("particles");
    std::ofstream(dir / "base.toml", std::ios::app) << "[flow]\nparticles = 100\n";
    const Result r = sh(sweep_cmd(dir, "out"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("flow.particles: a sweep sets flow.mass_holdup"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

// phase_diagram.csv's `stop`: a finished point whose averaging window ends before its
// run.duration stopped when steady, or at rest when the test passed for the bed's rest;
// one whose window ends at its duration ran to the cap; an unfinished one has none.
TEST(Sweep, StopColumnSaysWhyAFinishedPointEnded) {
    sweep::SweepPoint point;
    point.config.run.duration = 2000;
    const auto row = [&](double window_end, bool at_rest, const char* status,
                         std::optional<analysis::StopReason> known = std::nullopt) {
        analysis::Summary s;
        s.window_end = window_end;
        s.steady_at_rest = at_rest;
        if (known) {
            s.stop = analysis::StopState{};
            s.stop->reason = *known;
        }
        sweep::SweepTables t;
        t.rows.push_back({&point, status, s, "lattice"});
        const std::string csv = sweep::phase_diagram_csv(t);
        // The stop column, by the header's name (empty cells kept: the row ends with one).
        const std::vector<std::string> header = cells_of(csv.substr(0, csv.find('\n')));
        const std::vector<std::string> cells = cells_of(csv.substr(csv.find('\n') + 1) + "x");
        const auto at = std::find(header.begin(), header.end(), "stop") - header.begin();
        return cells.at(static_cast<std::size_t>(at));
    };
    EXPECT_EQ(row(1460, false, "finished"), "steady");
    EXPECT_EQ(row(600, true, "finished"), "rest");
    EXPECT_EQ(row(2000, true, "finished"), "duration");
    EXPECT_EQ(row(2000, false, "finished"), "duration");
    EXPECT_EQ(row(600, false, "unfinished"), "");
    // run.stop_when_known gives its own reason.
    EXPECT_EQ(row(812, false, "finished", analysis::StopReason::saturated), "saturated");
    EXPECT_EQ(row(2000, false, "finished", analysis::StopReason::cap), "cap");
    EXPECT_EQ(row(140, true, "finished", analysis::StopReason::rest), "rest");
}

// phase_diagram.csv gives V_L and tau (and their errors) as summary.json does: empty unless
// the fit saw the saturation (a bed that came to rest fits a diverging V_L).
TEST(Sweep, FitCellsAreEmptyUnlessTheSaturationWasSeen) {
    sweep::SweepPoint point;
    point.config.run.duration = 2000;
    const auto cells = [&](bool seen) {
        analysis::Summary s;
        s.fit.v_limit = seen ? 3.5 : 7.9e7;
        s.fit.tau = seen ? 120.0 : -9.1e10;
        s.fit.v_limit_err = 0.25;
        s.fit.tau_err = 4.0;
        s.saturation_seen = seen;
        sweep::SweepTables t;
        t.rows.push_back({&point, "finished", s});
        const std::string csv = sweep::phase_diagram_csv(t);
        const std::vector<std::string> c = cells_of(csv.substr(csv.find('\n') + 1));
        // V_L, tau are the 4th and 5th columns; V_L_err, tau_err the 13th and 14th.
        return std::vector<std::string>{c.at(3), c.at(4), c.at(12), c.at(13)};
    };
    EXPECT_EQ(cells(true), (std::vector<std::string>{"3.5", "120", "0.25", "4"}));
    EXPECT_EQ(cells(false), (std::vector<std::string>{"", "", "", ""}));
}

TEST(Sweep, RunsTheGridThenRerunsWithoutRecomputing) {
    const fs::path dir = make_sweep("grid");
    const Result first = sh(sweep_cmd(dir, "out", "--jobs 2"));
    ASSERT_EQ(first.status, 0) << first.output;
    const std::string table = slurp(dir / "out" / "phase_diagram.csv");
    EXPECT_EQ(table.substr(0, table.find(',', table.find("steady"))),
              "angle_deg,mass_holdup,N,V_L,tau,mu_b,mu_w,com_z,median_z,wall_weight_ratio,"
              "regime,steady");
    EXPECT_EQ(count(table, ",finished,"), 4) << table;
    // Without run.stop_when_steady every point ran its run.duration.
    EXPECT_EQ(count(table, ",3,duration,finished,"), 4) << table;
    for (const char* name : {"theta25_H2", "theta25_H4", "theta40_H2", "theta40_H4"}) {
        EXPECT_TRUE(fs::exists(dir / "out" / name / "summary.json")) << name;
        EXPECT_NE(table.find(name), std::string::npos);
    }
    // Every row carries a regime label.
    std::istringstream rows(table);
    std::string row;
    std::getline(rows, row);
    while (std::getline(rows, row)) {
        const std::vector<std::string> cells = cells_of(row);
        ASSERT_GE(cells.size(), 12u);
        EXPECT_EQ(cells[10].size(), 1u) << row;
        EXPECT_NE(std::string("URSCABG").find(cells[10]), std::string::npos) << row;
    }
    // N from the holdup: 2 * 6 * 6 * 8 / pi = 183.3.
    EXPECT_NE(table.find("25,2,183,"), std::string::npos);

    const auto stamp = fs::last_write_time(dir / "out" / "theta40_H4" / "timeseries.csv");
    const Result again = sh(sweep_cmd(dir, "out", "--jobs 2"));
    ASSERT_EQ(again.status, 0) << again.output;
    EXPECT_NE(again.output.find("4 points (4 already finished)"), std::string::npos)
        << again.output;
    EXPECT_EQ(fs::last_write_time(dir / "out" / "theta40_H4" / "timeseries.csv"), stamp);
    EXPECT_EQ(slurp(dir / "out" / "phase_diagram.csv"), table);
    // analyze DIR on the sweep writes the same table again.
    fs::remove(dir / "out" / "phase_diagram.csv");
    const Result analyzed =
        sh(std::string(CHUTEFLOW_BINARY) + " analyze " + (dir / "out").string());
    ASSERT_EQ(analyzed.status, 0) << analyzed.output;
    EXPECT_EQ(slurp(dir / "out" / "phase_diagram.csv"), table);
    EXPECT_TRUE(fs::exists(dir / "out" / "scaling.json"));
}

TEST(Sweep, InterruptedSweepResumesItsPoints) {
    const fs::path dir = make_sweep("interrupt", 6.0);
    const std::string pid_file = (dir / "pid").string();
    // Started in the background, sent SIGTERM once the first points wrote a checkpoint.
    // Built from a std::string: GCC 12 warns (-Wrestrict, a false positive) on "(" + string.
    const Result started = sh(std::string("(") + sweep_cmd(dir, "out", "--jobs 2") + " > " +
                              (dir / "log").string() + " 2>&1 & echo $! > " + pid_file + ")");
    ASSERT_EQ(started.status, 0);
    for (int k = 0; k < 3000 && !fs::exists(dir / "out" / "theta25_H4" / "checkpoint.bin"); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const Result killed = sh("kill -TERM $(cat " + pid_file + ")");
    ASSERT_EQ(killed.status, 0);
    for (int k = 0; k < 100 && sh("kill -0 $(cat " + pid_file + ")").status == 0; ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    // The sweep itself ends once its running points have written their checkpoints (it used
    // to wait forever for the points it had not started).
    ASSERT_NE(sh("kill -0 $(cat " + pid_file + ") 2> /dev/null").status, 0)
        << "the interrupted sweep is still running";
    const std::string log = slurp(dir / "log");
    EXPECT_NE(log.find("interrupted (checkpoint written)"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir / "out" / "theta40_H4" / "performance.json"));
    // The points stopped midway (a checkpoint, not finished): which ones depends on the
    // machine's speed, so they are read off the directory.
    std::vector<fs::path> stopped;
    for (const auto& point : fs::directory_iterator(dir / "out"))
        if (fs::exists(point.path() / "checkpoint.bin") &&
            !fs::exists(point.path() / "performance.json"))
            stopped.push_back(point.path());
    EXPECT_FALSE(stopped.empty());
    const Result resumed = sh(sweep_cmd(dir, "out", "--jobs 2"));
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    const std::string table = slurp(dir / "out" / "phase_diagram.csv");
    EXPECT_EQ(count(table, ",finished,"), 4) << table;
    for (const fs::path& point : stopped)
        EXPECT_NE(slurp(point / "run.log").find("continuing from the checkpoint"),
                  std::string::npos)
            << point;
}

TEST(Sweep, MpiRanksGiveTheSameTableAsLocalWorkers) {
#ifndef CHUTEFLOW_HAVE_MPI
    GTEST_SKIP() << "built without MPI";
#else
    if (sh("command -v mpirun").status != 0) GTEST_SKIP() << "no mpirun";
    const fs::path dir = make_sweep("mpi");
    ASSERT_EQ(sh(sweep_cmd(dir, "local", "--jobs 2")).status, 0);
    const Result r = sh(mpi_sweep_cmd(dir, "mpi"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(slurp(dir / "mpi" / "phase_diagram.csv"), slurp(dir / "local" / "phase_diagram.csv"));
    EXPECT_EQ(slurp(dir / "mpi" / "theta40_H4" / "timeseries.csv"),
              slurp(dir / "local" / "theta40_H4" / "timeseries.csv"));
#endif
}

TEST(Sweep, MpiRanksRunChainsAndAddedPointsAsLocalWorkersDo) {
#ifndef CHUTEFLOW_HAVE_MPI
    GTEST_SKIP() << "built without MPI";
#else
    if (sh("command -v mpirun").status != 0) GTEST_SKIP() << "no mpirun";
    // Each holdup a chain (one per rank) with a point added on it (as the refinement adds
    // them: chained from its lower neighbour, on that chain's rank), then the refinement
    // rounds every rank plans alike.
    const fs::path dir = make_sweep("mpi_chain");
    std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\nangles_deg = [25, 45]\n"
                                         "mass_holdups = [2, 4]\nchain = \"ascending\"\n"
                                         "refine = { angle_step = 5 }\npoints = [[35, 2]]\n";
    ASSERT_EQ(sh(sweep_cmd(dir, "local", "--jobs 2")).status, 0);
    const Result r = sh(mpi_sweep_cmd(dir, "mpi"));
    ASSERT_EQ(r.status, 0) << r.output;
    // The tables name each point's directory: the same names, the same values.
    EXPECT_EQ(slurp(dir / "mpi" / "phase_diagram.csv"), slurp(dir / "local" / "phase_diagram.csv"));
    EXPECT_EQ(slurp(dir / "mpi" / "sweep.toml").substr(0, 10),
              slurp(dir / "local" / "sweep.toml").substr(0, 10));
    const std::string table = slurp(dir / "mpi" / "phase_diagram.csv");
    EXPECT_NE(table.find(",theta45_H4,theta25_H4,"), std::string::npos) << table;
    EXPECT_NE(table.find(",finished,theta35_H2,theta25_H2,"), std::string::npos) << table;
#endif
}

TEST(Sweep, EmitSlurmWritesAnArrayAndItsTasksRunOnePointEach) {
    const fs::path dir = make_sweep("slurm");
    const Result r = sh(sweep_cmd(dir, "out", "--emit-slurm"));
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string array = slurp(dir / "out" / "sweep.slurm");
    EXPECT_NE(array.find("#SBATCH --array=0-3\n"), std::string::npos) << array;
    EXPECT_NE(array.find("for point in ${POINTS[$SLURM_ARRAY_TASK_ID]//,/ }; do"),
              std::string::npos)
        << array;
    EXPECT_NE(array.find("POINTS=(0 1 2 3)\n"), std::string::npos) << array;
    EXPECT_NE(slurp(dir / "out" / "aggregate.slurm").find(" analyze "), std::string::npos);
    EXPECT_NE(slurp(dir / "out" / "submit.sh").find("--dependency=afterany"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "out" / "theta25_H2")); // nothing run
    // What an array task does: one point.
    const std::string task = std::string(CHUTEFLOW_BINARY) + " sweep " +
                             (dir / "out" / "sweep.toml").string() + " --out " +
                             (dir / "out").string() + " --point ";
    ASSERT_EQ(sh(task + "3").status, 0);
    EXPECT_TRUE(fs::exists(dir / "out" / "theta40_H4" / "performance.json"));
    EXPECT_FALSE(fs::exists(dir / "out" / "theta25_H2"));
    const Result out_of_range = sh(task + "4");
    EXPECT_EQ(out_of_range.status, 2);
    EXPECT_NE(out_of_range.output.find("--point 4: the sweep has 4 points (0 to 3)"),
              std::string::npos);
}

TEST(Sweep, ShippedSweepExamplesPlanEveryPoint) {
    // --emit-slurm plans (and validates) every point without running one.
    for (const auto& [file, points] :
         {std::pair{"reduced_sweep.toml", 16}, std::pair{"paper_sweep.toml", 390}}) {
        const fs::path out = fs::temp_directory_path() / (std::string("chuteflow_example_") + file);
        fs::remove_all(out);
        const Result r = sh(std::string(CHUTEFLOW_BINARY) + " sweep " + CHUTEFLOW_SOURCE_DIR +
                            "/examples/" + file + " --out " + out.string() + " --emit-slurm");
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_NE(
            slurp(out / "sweep.slurm").find("#SBATCH --array=0-" + std::to_string(points - 1)),
            std::string::npos)
            << file;
    }
}

TEST(Sweep, AChainStartsEachPointFromItsPredecessorsFinalState) {
    const fs::path dir = make_sweep("chain");
    std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\nangles_deg = [40, 25]\n"
                                         "mass_holdups = [2]\nchain = \"both\"\n";
    const Result r = sh(sweep_cmd(dir, "out", "--jobs 2"));
    ASSERT_EQ(r.status, 0) << r.output;
    const fs::path out = dir / "out";
    // Ascending from the lattice at 25, then down again from 40's final state.
    const std::string table = slurp(out / "phase_diagram.csv");
    EXPECT_NE(table.find(",finished,theta25_H2,lattice,"), std::string::npos) << table;
    EXPECT_NE(table.find(",finished,theta40_H2,theta25_H2,\n"), std::string::npos) << table;
    EXPECT_NE(table.find(",finished,theta25_H2_down,theta40_H2,"), std::string::npos) << table;
    // The continued point holds the grains its predecessor ended with, as export-state writes
    // them (positions to 1e-9 D, velocities to 7 digits), and starts at its speed.
    ASSERT_EQ(sh(std::string(CHUTEFLOW_BINARY) + " export-state " + (out / "theta25_H2").string() +
                 " " + (dir / "final25.csv").string())
                  .status,
              0);
    EXPECT_EQ(slurp(out / "theta40_H2" / "initial_state.csv"), slurp(dir / "final25.csv"));
    EXPECT_EQ(count(slurp(dir / "final25.csv"), "\n"), 184); // the header and 183 grains
    const auto column = [](const std::string& csv, int row) {
        std::stringstream rows(csv);
        std::string line;
        for (int k = 0; k <= row && std::getline(rows, line);) ++k;
        return cells_of(line);
    };
    const std::string before = slurp(out / "theta25_H2" / "timeseries.csv");
    const std::string after = slurp(out / "theta40_H2" / "timeseries.csv");
    const int last = static_cast<int>(count(before, "\n")) - 1;
    EXPECT_NEAR(std::stod(column(after, 1)[1]), std::stod(column(before, last)[1]),
                1e-6 * std::abs(std::stod(column(before, last)[1])))
        << "vx_mean at the start of theta40_H2 against the end of theta25_H2";
    EXPECT_EQ(column(after, 1)[0], "0"); // its own clock
    // Both chains at 25 deg: the hysteresis cell is filled (0 or 1) on both rows.
    std::istringstream rows(table);
    std::string row;
    std::getline(rows, row);
    EXPECT_EQ(row.substr(row.rfind(",dir,")), ",dir,start,hysteretic");
    while (std::getline(rows, row)) {
        const std::vector<std::string> cells = cells_of(row + ",");
        if (cells[0] == "25") {
            EXPECT_TRUE(row.back() == '0' || row.back() == '1') << row;
        } else {
            EXPECT_EQ(row.back(), ',') << row;
        }
    }
    // Run again from the sweep's folder with a relative --out (as scripts/queue.sh does): every
    // point, chained ones included, is found finished (their init files are recorded as
    // absolute paths).
    const Result rel =
        sh("cd " + dir.string() + " && " + CHUTEFLOW_BINARY + " sweep sweep.toml --out rel && " +
           CHUTEFLOW_BINARY + " sweep sweep.toml --out rel");
    ASSERT_EQ(rel.status, 0) << rel.output;
    EXPECT_NE(rel.output.find("3 points (3 already finished)"), std::string::npos) << rel.output;
    // On a cluster the chain is one task, which runs its points in order; --point on the
    // chain's last runs the points before it first.
    ASSERT_EQ(sh(sweep_cmd(dir, "slurm", "--emit-slurm")).status, 0);
    const std::string array = slurp(dir / "slurm" / "sweep.slurm");
    EXPECT_NE(array.find("#SBATCH --array=0-0\n"), std::string::npos) << array;
    EXPECT_NE(array.find("POINTS=(1,0,2)\n"), std::string::npos) << array; // 25 deg first
    ASSERT_EQ(sh(std::string(CHUTEFLOW_BINARY) + " sweep " +
                 (dir / "slurm" / "sweep.toml").string() + " --out " + (dir / "slurm").string() +
                 " --point 2")
                  .status,
              0);
    for (const char* p : {"theta25_H2", "theta40_H2", "theta25_H2_down"})
        EXPECT_EQ(slurp(dir / "slurm" / p / "timeseries.csv"), slurp(out / p / "timeseries.csv"))
            << p;
}

// runs/ lost: a chain's finished points kept as their small files and final states (no
// checkpoint; python/bands_restore.py) are found finished, and the chain continues from the
// kept state exactly as the sweep that never lost them. A point kept without its start
// (initial_state.csv) is still found finished; one kept without its final state cannot be
// continued, and the point after it says so.
TEST(Sweep, AChainContinuesFromItsKeptFinalStatesWithoutCheckpoints) {
    const fs::path dir = make_sweep("restored");
    const auto write_sweep = [&](const std::string& angles) {
        std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\nangles_deg = " << angles
                                          << "\nmass_holdups = [2]\nchain = \"ascending\"\n";
    };
    write_sweep("[25, 30, 35]");
    ASSERT_EQ(sh(sweep_cmd(dir, "whole")).status, 0);
    write_sweep("[25, 30]");
    ASSERT_EQ(sh(sweep_cmd(dir, "first")).status, 0);
    // Each finished point has written its final grains, those of its last checkpoint.
    ASSERT_EQ(sh(std::string(CHUTEFLOW_BINARY) + " export-state " +
                 (dir / "first" / "theta30_H2").string() + " " + (dir / "final30.csv").string())
                  .status,
              0);
    EXPECT_EQ(slurp(dir / "first" / "theta30_H2" / "final_state.csv"), slurp(dir / "final30.csv"));
    for (const char* p : {"theta25_H2", "theta30_H2"}) {
        const fs::path kept = dir / "kept" / p;
        fs::create_directories(kept);
        for (const char* f : {"config.toml", "performance.json", "summary.json", "timeseries.csv",
                              "final_state.csv"})
            fs::copy_file(dir / "first" / p / f, kept / f);
    }
    // theta30_H2's config.toml names the first folder's start; the kept one names its own.
    {
        const fs::path config = dir / "kept" / "theta30_H2" / "config.toml";
        std::string text = slurp(config);
        const std::string from = (dir / "first" / "theta30_H2").string();
        text.replace(text.find(from), from.size(), (dir / "kept" / "theta30_H2").string());
        std::ofstream(config) << text;
    }
    write_sweep("[25, 30, 35]");
    const Result resumed = sh(sweep_cmd(dir, "kept"));
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("3 points (2 already finished)"), std::string::npos)
        << resumed.output;
    EXPECT_EQ(slurp(dir / "kept" / "theta35_H2" / "initial_state.csv"), slurp(dir / "final30.csv"));
    EXPECT_EQ(slurp(dir / "kept" / "theta35_H2" / "timeseries.csv"),
              slurp(dir / "whole" / "theta35_H2" / "timeseries.csv"));
    // Without theta30_H2's final state the next point cannot start, and says what to do.
    fs::remove_all(dir / "kept" / "theta35_H2");
    fs::remove(dir / "kept" / "theta30_H2" / "final_state.csv");
    const Result lacking = sh(sweep_cmd(dir, "kept"));
    EXPECT_NE(lacking.status, 0);
    EXPECT_NE(lacking.output.find("theta30_H2: no checkpoint to export (nor a final_state.csv: "
                                  "delete the folder to run the point again)"),
              std::string::npos)
        << lacking.output;
}

// A finished point continued to a longer duration ends in another state: its final_state.csv
// follows (a point continuing from it starts from where it now ends).
TEST(Sweep, AFinishedPointsFinalStateFollowsItsContinuation) {
    const fs::path dir = make_sweep("longer", 2.0);
    std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\nangles_deg = [30]\n"
                                         "mass_holdups = [2]\n";
    ASSERT_EQ(sh(sweep_cmd(dir, "out")).status, 0);
    const fs::path point = dir / "out" / "theta30_H2";
    const std::string first = slurp(point / "final_state.csv");
    std::ofstream(dir / "base.toml") << "[geometry]\nlength = 6\nwidth = 8\n[run]\nduration = 3\n"
                                        "[output]\nfield_window = 2\nfield_bin = 0.5\n"
                                        "checkpoint_interval = 1\n";
    const Result longer = sh(sweep_cmd(dir, "out"));
    ASSERT_EQ(longer.status, 0) << longer.output;
    ASSERT_EQ(sh(std::string(CHUTEFLOW_BINARY) + " export-state " + point.string() + " " +
                 (dir / "now.csv").string())
                  .status,
              0);
    EXPECT_EQ(slurp(point / "final_state.csv"), slurp(dir / "now.csv"));
    EXPECT_NE(slurp(point / "final_state.csv"), first);
}

TEST(Sweep, AddedPointsContinueFromTheirLowerNeighbourAndLeaveTheGridsChainAlone) {
    const fs::path dir = make_sweep("added");
    const io::SweepSpec spec = io::parse_sweep(
        "base = \"base.toml\"\nangles_deg = [20, 28]\nmass_holdups = [4]\nchain = \"both\"\n"
        "refine = { angle_step = 2, mass_holdups = [4, 6] }\npoints = [[24, 4], [22, 4]]\n",
        "s.toml", dir.string());
    EXPECT_EQ(spec.refine_angle_step, 2);
    const sweep::SweepPlan plan = sweep::plan_sweep(spec, 1);
    std::map<std::string, std::string> start;
    for (const auto& p : plan.points)
        start[p.name] = p.predecessor ? plan.points[*p.predecessor].name : "lattice";
    EXPECT_EQ(start, (std::map<std::string, std::string>{
                         {"theta20_H4", "lattice"},
                         {"theta28_H4", "theta20_H4"}, // as without the added points
                         {"theta24_H4", "theta20_H4"},
                         {"theta22_H4", "theta20_H4"}, // its lower neighbour (24 is above it)
                         {"theta20_H4_down", "theta28_H4"},
                         {"theta24_H4_down", "theta28_H4"},
                         {"theta22_H4_down", "theta24_H4_down"}}));
    // The resolved sweep keeps the added points and the refinement, so analyze plans them.
    const io::SweepSpec back = io::parse_sweep(io::sweep_to_toml(spec), "r.toml", dir.string());
    EXPECT_EQ(back.extra_points, spec.extra_points);
    EXPECT_EQ(back.refine_mass_holdups, spec.refine_mass_holdups);
    // Without holdups to add, as examples/bands_sweep.toml.
    io::SweepSpec angles_only = spec;
    angles_only.refine_mass_holdups.clear();
    EXPECT_EQ(
        io::parse_sweep(io::sweep_to_toml(angles_only), "r.toml", dir.string()).refine_angle_step,
        2);
}

// chain_velocity = "paper_law": each chained point starts with its predecessor's motion
// scaled by the paper's V_L(theta) = H^1/4 (122 sin theta - 37) from the predecessor's angle
// to its own (down a descending chain, slower); a lattice start is not scaled, nor a point
// below the law's onset (~17.7 deg), where it predicts no flow.
TEST(Sweep, PaperLawChainVelocityStartsEachChainedPointAtTheLawsSpeed) {
    const fs::path dir = make_sweep("chain_velocity");
    const auto law = [](double deg) { return 122.0 * std::sin(deg * std::numbers::pi / 180) - 37; };
    const io::SweepSpec spec =
        io::parse_sweep("base = \"base.toml\"\nangles_deg = [16, 25, 40]\nmass_holdups = [4]\n"
                        "chain = \"both\"\nchain_velocity = \"paper_law\"\n",
                        "s.toml", dir.string());
    EXPECT_EQ(spec.chain_velocity, "paper_law");
    EXPECT_EQ(io::parse_sweep(io::sweep_to_toml(spec), "r.toml", dir.string()).chain_velocity,
              "paper_law");
    const sweep::SweepPlan plan = sweep::plan_sweep(spec, 1);
    std::map<std::string, double> scale;
    for (const auto& p : plan.points) scale[p.name] = plan.run_config("out", p).init.velocity_scale;
    EXPECT_EQ(scale.at("theta16_H4"), 1.0); // the lattice start
    EXPECT_EQ(scale.at("theta25_H4"), 1.0); // from 16 deg: no law there
    EXPECT_NEAR(scale.at("theta40_H4"), law(40) / law(25), 1e-12);
    EXPECT_NEAR(scale.at("theta25_H4_down"), law(25) / law(40), 1e-12);
    EXPECT_EQ(scale.at("theta16_H4_down"), 1.0);
    EXPECT_NEAR(law(40) / law(25), 2.8449, 1e-4);
    // Without the key, the predecessor's motion as it ended.
    const io::SweepSpec kept =
        io::parse_sweep("base = \"base.toml\"\nangles_deg = [25, 40]\nmass_holdups = [4]\n"
                        "chain = \"ascending\"\n",
                        "s.toml", dir.string());
    EXPECT_EQ(kept.chain_velocity, "kept");
    const sweep::SweepPlan kept_plan = sweep::plan_sweep(kept, 1);
    for (const auto& p : kept_plan.points)
        EXPECT_EQ(kept_plan.run_config("out", p).init.velocity_scale, 1.0) << p.name;
}

// The local pool takes points while it runs (the refinement's, asked after each point that
// finishes): one added on the thin holdup's chain once its first point has finished runs,
// chained from it, before the thick holdup's chain ends and within the same pool.
TEST(Sweep, ThePoolRunsPointsAddedWhileAnotherChainRuns) {
    const fs::path dir = make_sweep("grow", 1.0);
    io::SweepSpec spec =
        io::parse_sweep("base = \"base.toml\"\nangles_deg = [25, 45]\nmass_holdups = [1, 4]\n"
                        "chain = \"ascending\"\n",
                        "s.toml", dir.string());
    const fs::path out = dir / "out";
    fs::create_directories(out);
    const auto resolve = [&] {
        sweep::SweepPlan plan = sweep::plan_sweep(spec, 1);
        std::ofstream(out / "sweep.toml") << io::sweep_to_toml(plan.spec);
        return plan;
    };
    const sweep::SweepPlan plan = resolve();
    std::vector<std::size_t> all(plan.points.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    int asked = 0;
    bool thick_chain_running = false;
    const sweep::GrowPool grow =
        [&](const sweep::SweepPlan& current) -> std::optional<sweep::PoolGrowth> {
        ++asked;
        EXPECT_EQ(current.points.size(), spec.extra_points.empty() ? 4u : 5u);
        if (!spec.extra_points.empty() || !fs::exists(out / "theta25_H1" / "performance.json"))
            return std::nullopt;
        thick_chain_running = !fs::exists(out / "theta45_H4" / "performance.json");
        spec.extra_points.emplace_back(35.0, 1.0);
        sweep::PoolGrowth g{resolve(), {}};
        for (std::size_t i = 0; i < g.plan.points.size(); ++i)
            if (!sweep::point_finished(g.plan, g.plan.points[i], out.string()))
                g.indices.push_back(i);
        return g;
    };
    const sweep::PoolOptions options{CHUTEFLOW_BINARY, (out / "sweep.toml").string(), out.string(),
                                     2};
    const sweep::PoolResult r = sweep::run_local_pool(plan, all, options, grow);
    EXPECT_EQ(r.finished, 5u);
    EXPECT_EQ(r.failed, 0u);
    EXPECT_EQ(asked, 5); // once after each point
    EXPECT_TRUE(thick_chain_running);
    const sweep::SweepPlan grown = sweep::plan_sweep(spec, 1);
    for (const auto& p : grown.points)
        EXPECT_TRUE(sweep::point_finished(grown, p, out.string())) << p.name;
    // Chained from its lower neighbour's final state.
    ASSERT_EQ(sh(std::string(CHUTEFLOW_BINARY) + " export-state " + (out / "theta25_H1").string() +
                 " " + (dir / "final25.csv").string())
                  .status,
              0);
    EXPECT_EQ(slurp(out / "theta35_H1" / "initial_state.csv"), slurp(dir / "final25.csv"));
}

// A point listed before its predecessor, whose own predecessor is neither in the pool nor
// finished: both are reported (the later one dropped first, the earlier one with it), and the
// pool returns without starting either.
TEST(Sweep, ThePoolReportsAPointWhosePredecessorIsDroppedAfterIt) {
    const fs::path dir = make_sweep("dropped_later");
    const io::SweepSpec spec =
        io::parse_sweep("base = \"base.toml\"\nangles_deg = [25, 30, 35]\nmass_holdups = [2]\n"
                        "chain = \"ascending\"\n",
                        "s.toml", dir.string());
    const sweep::SweepPlan plan = sweep::plan_sweep(spec, 1);
    ASSERT_EQ(plan.points[2].name, "theta35_H2");
    ASSERT_EQ(plan.points[1].name, "theta30_H2");
    const sweep::PoolOptions options{"/nonexistent/chuteflow", (dir / "sweep.toml").string(),
                                     (dir / "out").string(), 2};
    const sweep::PoolResult r = sweep::run_local_pool(plan, {2, 1}, options);
    EXPECT_EQ(r.finished, 0u);
    ASSERT_EQ(r.failed, 2u);
    EXPECT_EQ(r.failures,
              (std::vector<std::string>{"theta30_H2: its predecessor theta25_H2 has not finished",
                                        "theta35_H2: its predecessor theta30_H2 did not finish"}));
}

TEST(Sweep, AChainStopsAtAPointThatFailsAndSaysWhy) {
    // The chain's first point cannot run (its directory holds a run of another configuration):
    // it fails, the points after it are not started and say why, and the sweep exits 3.
    const fs::path dir = make_sweep("chain_fails");
    std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\nangles_deg = [25, 40]\n"
                                         "mass_holdups = [2]\nchain = \"ascending\"\n";
    fs::create_directories(dir / "out" / "theta25_H2");
    std::ofstream(dir / "out" / "theta25_H2" / "config.toml") << "[flow]\nangle_deg = 3\n";
    const Result r = sh(sweep_cmd(dir, "out", "--jobs 2"));
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("theta40_H2: its predecessor theta25_H2 did not finish"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "out" / "theta40_H2" / "timeseries.csv"));
}
