// What the paper measures, through whole runs: boundary frictions, the wall weight ratio,
// the files of the run directory and `analyze`.
#include "analysis/steady_state.hpp"
#include "app/build_provenance.hpp"
#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"
#include "app/run_simulation.hpp"
#include "io/config.hpp"
#include "io/csv_reader.hpp"
#include "io/provenance_comment.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace chuteflow;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

analysis::Summary run_with_grains(const std::string& name, const std::string& grains_csv,
                                  const std::vector<std::string>& overrides) {
    const fs::path dir = fs::temp_directory_path() / ("chuteflow_meas_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "grains.csv") << "x,y,z,vx,vy,vz\n" << grains_csv;
    std::vector<std::string> all = {"geometry.length=20", "geometry.width=10", "flow.angle_deg=0",
                                    "run.threads=1", "init.file=" + (dir / "grains.csv").string()};
    all.insert(all.end(), overrides.begin(), overrides.end());
    const app::PreparedRun run = app::prepare_run(io::parse_config("", "test", "/tmp", all));
    app::run_simulation(run, {(dir / "run").string(), false, nullptr, false});
    return app::analyze_run_directory((dir / "run").string());
}
} // namespace

// Grains launched along a horizontal base slide until friction has spun them up to rolling
// (at t = 2 v0 / (7 mu g) = 2.4 for v0 = 5): meanwhile the base friction is mu_m exactly.
TEST(Measurements, BaseFrictionOfSlidingGrainsIsTheWallFrictionCoefficient) {
    std::string grains;
    for (int k = 0; k < 10; ++k)
        grains += std::to_string(1.0 + 2.0 * k) + "," + std::to_string(2.0 + 0.6 * k) +
                  ",0.499995,5,0,0\n";
    const auto s =
        run_with_grains("sliding", grains, {"run.duration=2", "output.field_window=1.5"});
    EXPECT_NEAR(s.mu_b.value, 0.596, 1e-4);
    EXPECT_LT(s.mu_b.error, 1e-3);
    EXPECT_TRUE(std::isnan(s.mu_w.value)); // no wall contact at all
    // Decelerating at mu g: the mean velocity drops by 0.596 per time unit.
    EXPECT_NEAR(s.vx_mean.value, 5.0 - 0.596 * 1.25, 1e-3);
}

// A grain brushing down the side wall drags it down (friction up on the grain): the grains
// push down on the walls and the ratio is positive; brushing up, negative (the paper's
// supported flows, where grains rebound upward on the walls).
TEST(Measurements, WallWeightRatioIsPositiveWhenGrainsPushDownOnTheWalls) {
    const std::string resting = "10,5,0.499995,0,0,0\n";
    const auto down = run_with_grains(
        "wall_down", resting + "5,0.52,3,0,-0.5,-2\n",
        {"run.duration=0.3", "output.sample_interval=0.01", "output.field_window=0.3"});
    const auto up = run_with_grains(
        "wall_up", resting + "5,0.52,3,0,-0.5,2\n",
        {"run.duration=0.3", "output.sample_interval=0.01", "output.field_window=0.3"});
    EXPECT_GT(down.wall_weight_ratio.value, 0.0);
    EXPECT_LT(up.wall_weight_ratio.value, 0.0);
    EXPECT_GT(down.mu_w.value, 0.0);
}

// Grains at rest on a horizontal base: the kinetic energy is steady (zero) once a window
// of it exists; the run then averages one more window and stops long before its duration.
TEST(Measurements, StopWhenSteadyEndsTheRunOneWindowAfterSteadiness) {
    std::string grains;
    for (int k = 0; k < 10; ++k) grains += std::to_string(1.0 + 2.0 * k) + ",5,0.499995,0,0,0\n";
    const auto s = run_with_grains("steady", grains,
                                   {"run.duration=100", "output.field_window=1",
                                    "output.sample_interval=0.02", "run.stop_when_steady=true"});
    EXPECT_TRUE(s.steady.steady);
    // Tested every 10 samples once a window (50 samples) exists: steady at t = 1, so the
    // fields average over [1, 2] and the run ends at t = 2.
    EXPECT_NEAR(s.window_end, 2.0, 1e-9);
    EXPECT_NEAR(s.window_start, 1.0, 1e-9);
    // The summary, read off the series afterwards, finds the time the run stopped on.
    EXPECT_NEAR(s.steady_seen_at, 1.0, 1e-9);
}

// Grains dropped from 0.1 D onto a horizontal base bounce (e = 0.8: heights x0.64 a bounce)
// and come to rest within a few time units: their energy falls below kRestEnergyPerGrain
// and stays there, they do not move along x, so run.stop_when_steady takes them for grains
// at rest once a kRestWindow of that exists, averages one field window and stops, without
// first waiting a field window (200) for the halves' test.
TEST(Measurements, StopWhenSteadyEndsARunWhoseGrainsCameToRest) {
    std::string grains;
    for (int k = 0; k < 10; ++k) grains += std::to_string(1.0 + 2.0 * k) + ",5,0.6,0,0,0\n";
    const auto s = run_with_grains("rest", grains,
                                   {"run.duration=1000", "output.field_window=200",
                                    "output.sample_interval=0.05", "run.stop_when_steady=true"});
    EXPECT_TRUE(s.steady.steady);
    EXPECT_TRUE(s.steady_at_rest);
    EXPECT_LT(s.kinetic_energy.value, analysis::kRestEnergyPerGrain * 10);
    // At rest from a few time units on: the test passes at kRestWindow plus those.
    EXPECT_GT(s.steady_seen_at, analysis::kRestWindow);
    EXPECT_LT(s.steady_seen_at, analysis::kRestWindow + 10.0);
    EXPECT_NEAR(s.window_start, s.steady_seen_at, 0.05 + 1e-9);
    EXPECT_NEAR(s.window_end, s.steady_seen_at + 200.0, 1e-6);
}

TEST(Measurements, RunWritesFieldsProfileAndSummaryThatAnalyzeReproduces) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_meas_files";
    fs::remove_all(dir);
    const app::PreparedRun run = app::prepare_run(io::parse_config(
        "", "test", "/tmp",
        {"geometry.length=8", "geometry.width=12", "flow.angle_deg=30", "flow.mass_holdup=3",
         "run.duration=3", "output.field_window=2", "run.threads=2"}));
    app::run_simulation(run, {dir.string(), false, nullptr, false});
    for (const char* f : {"config.toml", "timeseries.csv", "fields.csv", "profile.csv",
                          "base_profile.csv", "summary.json"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    const auto fields = io::read_csv_columns((dir / "fields.csv").string());
    for (const char* c : {"y", "z", "nu", "vx", "vy", "vz", "T"}) EXPECT_TRUE(fields.count(c)) << c;
    const auto profile = io::read_csv_columns((dir / "profile.csv").string());
    for (const char* c : {"z", "nu", "vx", "vy", "vz", "T"}) EXPECT_TRUE(profile.count(c)) << c;
    // The base layer is dense and flows downstream.
    EXPECT_GT(profile.at("nu")[1], 0.3);
    EXPECT_GT(profile.at("vx")[1], 0.0);
    const std::string summary = slurp(dir / "summary.json");
    for (const char* k :
         {"\"N\"", "\"mass_holdup\"", "\"angle_deg\"", "\"V_L\"", "\"V_0\"", "\"tau\"", "\"mu_b\"",
          "\"mu_w\"", "\"com_z\"", "\"median_z\"", "\"wall_weight_ratio\"", "\"steady\"",
          "\"regime\"", "\"mu_b_err\"", "\"com_z_err\"", "\"steady_seen_at\""})
        EXPECT_NE(summary.find(k), std::string::npos) << k;
    app::analyze_run_directory(dir.string());
    EXPECT_EQ(slurp(dir / "summary.json"), summary);
    // The summary names the build that ran the run, read from config.toml's comment: a
    // run made by another build keeps that build's name when this one analyzes it, and a
    // run whose config.toml has no comment (an older run) gets nulls.
    EXPECT_NE(summary.find("\"chuteflow_commit\": \"" + app::build_provenance().commit + "\""),
              std::string::npos);
    const std::string config = slurp(dir / "config.toml");
    const std::string body = config.substr(0, config.find("\n# written by chuteflow"));
    const io::Provenance other{"0.0.9", "0123456789ab-dirty", "Clang 17.0.1, libc++", " -O2",
                               "aarch64"};
    std::ofstream(dir / "config.toml") << body << io::provenance_comment(other);
    app::analyze_run_directory(dir.string());
    const std::string by_other = slurp(dir / "summary.json");
    EXPECT_NE(by_other.find("\"chuteflow_commit\": \"0123456789ab-dirty\""), std::string::npos);
    EXPECT_NE(by_other.find("\"build_compiler\": \"Clang 17.0.1, libc++\""), std::string::npos);
    std::ofstream(dir / "config.toml") << body;
    app::analyze_run_directory(dir.string());
    EXPECT_NE(slurp(dir / "summary.json").find("\"chuteflow_commit\": null"), std::string::npos);
    std::ofstream(dir / "config.toml") << config;

    // fields.h5 holds the same map as fields.csv.
    const hid_t file = H5Fopen((dir / "fields.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t set = H5Dopen2(file, "nu", H5P_DEFAULT);
    ASSERT_GE(set, 0);
    const hid_t space = H5Dget_space(set);
    hsize_t dims[2] = {0, 0};
    ASSERT_EQ(H5Sget_simple_extent_ndims(space), 2);
    H5Sget_simple_extent_dims(space, dims, nullptr);
    std::vector<double> nu(dims[0] * dims[1]);
    EXPECT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, nu.data()), 0);
    H5Sclose(space);
    H5Dclose(set);
    H5Fclose(file);
    EXPECT_EQ(dims[1], 12u); // y bins of the 12 D wide channel
    EXPECT_EQ(nu, fields.at("nu"));
}

// config.toml's provenance comment reads back as the build that wrote it, whatever its
// compiler's name holds; text without it, or a mangled one, reads as none.
TEST(Provenance, TheCommentOfConfigTomlReadsBack) {
    const io::Provenance built = app::build_provenance();
    EXPECT_EQ(io::provenance_from_comment("[run]\nseed = 1\n" + io::provenance_comment(built)),
              built);
    const io::Provenance odd{"1.2.3", "abc (x)", "GNU 12.2.0, ISA-like, name", " -O3 -march=native",
                             "x86-64 AVX2 FMA"};
    EXPECT_EQ(io::provenance_from_comment(io::provenance_comment(odd)), odd);
    EXPECT_FALSE(io::provenance_from_comment("[run]\nseed = 1\n"));
    EXPECT_FALSE(io::provenance_from_comment("# written by chuteflow 0.1.0\n# flags: -O3\n"));
}
