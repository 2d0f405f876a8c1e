// A point taken to LAMMPS and back (docs/lammps.md): exported, run by LAMMPS under MPI
// (domain decomposition over two ranks), imported, and compared with chuteflow's own run of
// the same export. Skipped, with the reason printed, where LAMMPS is not installed
// (scripts/install_deps.sh installs Debian's `lammps`).
#include "io/csv_reader.hpp"
#include "process.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>

namespace fs = std::filesystem;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

namespace {

const std::string kBin = CHUTEFLOW_BINARY;

bool have(const std::string& program) {
    int status = 0;
    shell("command -v " + program + " > /dev/null 2>&1", &status);
    return status == 0;
}

// LAMMPS on two ranks where mpirun is there (root is allowed: CI runs as root), else serial.
std::string lammps_command() {
    if (have("mpirun")) return "mpirun --allow-run-as-root --oversubscribe -np 2 lmp";
    return "lmp";
}

double mean_between(const chuteflow::analysis::Columns& ts, const std::string& column, double from,
                    double to) {
    const auto& t = ts.at("t");
    const auto& v = ts.at(column);
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= from - 1e-9 && t[k] <= to + 1e-9) {
            sum += v[k];
            ++n;
        }
    return n ? sum / n : std::nan("");
}

// The export, LAMMPS' run of it, the import, and chuteflow's own run of the same point.
struct Exchange {
    fs::path dir, imported, own;
    chuteflow::analysis::Columns lammps, chuteflow;
};

Exchange exchange(const std::string& name, const std::string& config) {
    Exchange e;
    e.dir = fs::temp_directory_path() / ("chuteflow_lammps_" + name);
    fs::remove_all(e.dir);
    fs::create_directories(e.dir);
    std::ofstream(e.dir / "point.toml") << config;
    int status = 0;
    std::string out = shell(kBin + " export lammps " + (e.dir / "point.toml").string() + " " +
                                (e.dir / "lmp").string() + " 2>&1",
                            &status);
    EXPECT_EQ(status, 0) << out;
    out = shell("cd " + (e.dir / "lmp").string() + " && " + lammps_command() +
                    " -in in.chute -log log.lammps 2>&1",
                &status);
    EXPECT_EQ(status, 0) << out;
    e.imported = e.dir / "imported";
    out = shell(kBin + " import lammps " + (e.dir / "lmp").string() + " " + e.imported.string() +
                    " 2>&1",
                &status);
    EXPECT_EQ(status, 0) << out;
    e.own = e.dir / "own";
    out = shell(kBin + " run " + (e.dir / "lmp" / "chuteflow.toml").string() + " --out " +
                    e.own.string() + " --set run.threads=1 2>&1",
                &status);
    EXPECT_EQ(status, 0) << out;
    e.lammps = chuteflow::io::read_csv_columns((e.imported / "timeseries.csv").string());
    e.chuteflow = chuteflow::io::read_csv_columns((e.own / "timeseries.csv").string());
    return e;
}

// M dV/dt = M sin(theta) - base_fx - walls_fx, summed over the imported samples (each load
// the mean over the interval ending at its row): the import's signs and units of the loads.
void expect_momentum_balance(const chuteflow::analysis::Columns& ts, double grains,
                             double angle_deg) {
    const auto& t = ts.at("t");
    const auto& v = ts.at("vx_mean");
    const double pull = grains * std::sin(angle_deg * std::numbers::pi / 180.0);
    double impulse = 0.0;
    for (std::size_t k = 1; k < t.size(); ++k)
        impulse += (t[k] - t[k - 1]) * (pull - ts.at("base_fx")[k] - ts.at("walls_fx")[k]);
    const double gained = grains * (v.back() - v.front());
    EXPECT_NEAR(gained, impulse, 0.01 * pull * (t.back() - t.front()));
}

} // namespace

// The paper's law and walls in a 20 x 8 channel at H~ = 4 (1,222 grains), 30 degrees, from
// the lattice: the same trajectory until the flow's chaos parts the two engines (two
// chuteflow runs that differ only in their thread count part by up to 1.7 % in V at t = 4
// from the same start); over 1 <= t <= 3 the mean V and centre-of-mass height agree within
// 1 %. The imported loads balance the momentum, and the import has a summary and fields.
TEST(Lammps, ExportedPointRunsUnderMpiAndImportsAsTheSameRun) {
    if (!have("lmp")) GTEST_SKIP() << "LAMMPS (lmp) is not installed: apt-get install lammps";
    const Exchange e = exchange("flat", "[geometry]\nlength = 20\nwidth = 8\n"
                                        "[flow]\nangle_deg = 30\nmass_holdup = 4\n"
                                        "[run]\nduration = 3\nseed = 5\n"
                                        "[output]\nfield_window = 1\n");
    for (const char* c : {"vx_mean", "com_z", "kinetic_energy"}) {
        const double a = mean_between(e.lammps, c, 1.0, 3.0);
        const double b = mean_between(e.chuteflow, c, 1.0, 3.0);
        EXPECT_NEAR(a, b, 0.01 * std::abs(b)) << c;
    }
    // The loads, impulsive and noisier: the base's within 2 %.
    EXPECT_NEAR(mean_between(e.lammps, "base_fz", 1.0, 3.0),
                mean_between(e.chuteflow, "base_fz", 1.0, 3.0),
                0.02 * std::abs(mean_between(e.chuteflow, "base_fz", 1.0, 3.0)));
    expect_momentum_balance(e.lammps, 1222, 30.0);
    for (const char* f : {"summary.json", "fields.csv", "profile.csv", "fields_final.csv"})
        EXPECT_TRUE(fs::exists(e.imported / f)) << f;
    const std::string summary = slurp(e.imported / "summary.json");
    EXPECT_NE(summary.find("\"regime\""), std::string::npos) << summary;
    // `analyze` reproduces the imported summary from the imported files.
    const std::string before = summary;
    int status = 0;
    shell(kBin + " analyze " + e.imported.string() + " 2>&1", &status);
    EXPECT_EQ(status, 0);
    EXPECT_EQ(slurp(e.imported / "summary.json"), before);
}

// A bumpy base (glued grains frozen in LAMMPS, the walls' material against them): the same
// flow while the engines track each other, and the base's load with the glued grains' share
// (most of it) counted in.
TEST(Lammps, BumpyBaseCarriesTheWeightInTheImport) {
    if (!have("lmp")) GTEST_SKIP() << "LAMMPS (lmp) is not installed: apt-get install lammps";
    const Exchange e = exchange("bumpy", "[geometry]\nlength = 12\nwidth = 8\n"
                                         "[flow]\nangle_deg = 30\nmass_holdup = 3\n"
                                         "[base]\nkind = \"bumpy\"\n"
                                         "[run]\nduration = 2\nseed = 3\n"
                                         "[output]\nfield_window = 1\n");
    const std::string summary = slurp(e.imported / "summary.json");
    const double n = std::stod(summary.substr(summary.find("\"N\": ") + 5));
    // V within 1 %; the base's load, the impacts of a pile settling onto glued grains (noisier:
    // measured 1.9 % apart), within 4 %: without the glued grains' share LAMMPS' would be a
    // fraction of it.
    for (const auto& [c, tolerance] : {std::pair{"vx_mean", 0.01}, std::pair{"base_fz", 0.04}}) {
        const double b = mean_between(e.chuteflow, c, 0.5, 1.5);
        EXPECT_NEAR(mean_between(e.lammps, c, 0.5, 1.5), b, tolerance * std::abs(b)) << c;
    }
    expect_momentum_balance(e.lammps, n, 30.0);
}

// Rolling resistance exports as LAMMPS' `rolling sds` with chuteflow's rolling spring (k_t, g_t,
// mu_r): a thin flow on the flat base at 25 degrees, the couple on every contact. Measured:
// V 0.5839 (LAMMPS) against 0.5841 (chuteflow) over t = 1-3, where without the couple it is
// 0.690: the engines agree to 1 % on an effect of 18 %.
TEST(Lammps, RollingFrictionRunsAsLammpsRollingSds) {
    if (!have("lmp")) GTEST_SKIP() << "LAMMPS (lmp) is not installed: apt-get install lammps";
    const std::string config = "[geometry]\nlength = 12\nwidth = 8\n"
                               "[flow]\nangle_deg = 25\nmass_holdup = 2\n"
                               "[contact]\nrolling_friction = 0.2\n"
                               "[wall]\nrolling_friction = 0.2\n"
                               "[run]\nduration = 3\nseed = 5\n"
                               "[output]\nfield_window = 1\n";
    const Exchange e = exchange("rolling", config);
    EXPECT_NE(slurp(e.dir / "lmp" / "in.chute").find("rolling sds"), std::string::npos);
    const double v = mean_between(e.chuteflow, "vx_mean", 1.0, 3.0);
    EXPECT_NEAR(mean_between(e.lammps, "vx_mean", 1.0, 3.0), v, 0.01 * v);
    int status = 0;
    const fs::path free = e.dir / "free";
    shell(kBin + " run " + (e.dir / "lmp" / "chuteflow.toml").string() + " --out " + free.string() +
              " --set run.threads=1 --set contact.rolling_friction=0 --set wall.rolling_friction=0"
              " 2>&1",
          &status);
    ASSERT_EQ(status, 0);
    const auto without = chuteflow::io::read_csv_columns((free / "timeseries.csv").string());
    EXPECT_GT(mean_between(without, "vx_mean", 1.0, 3.0), 1.1 * v); // the couple slows it
}

// A run directory in place of the configuration (DESIGN.md): its configuration, from its
// latest checkpoint's grains (no LAMMPS needed to write the export).
TEST(Lammps, ARunDirectoryExportsFromItsLatestCheckpoint) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_lammps_from_run";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "point.toml") << "[geometry]\nlength = 6\nwidth = 6\n"
                                         "[flow]\nmass_holdup = 2\n[run]\nduration = 0.05\n";
    int status = 0;
    std::string out = shell(kBin + " run " + (dir / "point.toml").string() + " --out " +
                                (dir / "run").string() + " 2>&1",
                            &status);
    ASSERT_EQ(status, 0) << out;
    out = shell(kBin + " export lammps " + (dir / "run").string() + " " + (dir / "lmp").string() +
                    " 2>&1",
                &status);
    ASSERT_EQ(status, 0) << out;
    const std::string config = slurp(dir / "lmp" / "chuteflow.toml");
    EXPECT_NE(config.find((dir / "lmp" / "initial_state.csv").string()), std::string::npos)
        << config;
    const std::string data = slurp(dir / "lmp" / "data.chute");
    const std::string state = slurp(dir / "lmp" / "initial_state.csv");
    // "N atoms" opens the data file's header, after its title line; the state file has a
    // header row and a row a grain.
    const auto atoms = std::stoul(data.substr(data.find("\n\n") + 2));
    const auto rows = static_cast<unsigned long>(std::count(state.begin(), state.end(), '\n'));
    EXPECT_EQ(atoms, rows - 1);
}

// What LAMMPS cannot run with the same physics is refused by name, and nothing is written.
TEST(Lammps, ExportRefusesWhatLammpsCannotReproduce) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_lammps_refusals";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "hertz.toml") << "[contact]\nlaw = \"hertz\"\n";
    std::ofstream(dir / "poly.toml") << "[grains]\npolydispersity = 0.1\n";
    for (const auto& [file, key] : {std::pair{"hertz.toml", "contact.law"},
                                    std::pair{"poly.toml", "grains.polydispersity"}}) {
        int status = 0;
        const std::string out = shell(kBin + " export lammps " + (dir / file).string() + " " +
                                          (dir / "out").string() + " 2>&1",
                                      &status);
        EXPECT_EQ(status, 2) << out;
        EXPECT_NE(out.find("chuteflow: error: " + std::string(key)), std::string::npos) << out;
        EXPECT_FALSE(fs::exists(dir / "out" / "in.chute"));
    }
}
