// `chuteflow report`: every figure a valid PNG, one self-contained report.html.
#include "process.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using chuteflow::testing::count;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

// A PNG: the signature, then an IHDR chunk with a non-zero size, and an IEND at the end.
void expect_png(const fs::path& p) {
    const std::string b = slurp(p);
    ASSERT_GT(b.size(), 1000u) << p;
    EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
    EXPECT_EQ(b.substr(12, 4), "IHDR") << p;
    const auto be32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(b[at + k]);
        return v;
    };
    EXPECT_GT(be32(16), 100u) << p; // width
    EXPECT_GT(be32(20), 100u) << p; // height
    EXPECT_EQ(b.substr(b.size() - 8, 4), "IEND") << p;
}

const std::string kBin = CHUTEFLOW_BINARY;

} // namespace

TEST(Report, RunFiguresAreImagesInOneHtml) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_report_run";
    fs::remove_all(dir);
    int status = 0;
    shell(kBin + " run " + CHUTEFLOW_SOURCE_DIR +
              "/examples/default.toml --set geometry.width=10 --set geometry.length=6 --set "
              "run.duration=2 --set output.field_window=1 --out " +
              dir.string(),
          &status);
    ASSERT_EQ(status, 0);
    const std::string out = shell(kBin + " report " + dir.string(), &status);
    ASSERT_EQ(status, 0) << out;
    // The run's figures, then the rheology's (its fields carry the stress); kinetic_theory.png
    // needs gas bins, which this dense little run has too few grains in.
    for (const char* f :
         {"velocity.png", "kinetic_energy.png", "lateral_position.png", "profiles.png", "maps.png",
          "secondary_flow.png", "rheology_maps.png", "mu_of_I.png", "stress_balance.png"})
        expect_png(dir / "report" / f);
    const std::string html = slurp(dir / "report" / "report.html");
    EXPECT_EQ(count(html, "src='data:image/png;base64,"), 9);
    // The same files from a notebook: the chuteflow package loads them into NumPy arrays.
    const std::string loaded =
        shell("/usr/bin/python3 -c \"import sys; sys.path.insert(0, '" +
                  std::string(CHUTEFLOW_SOURCE_DIR) +
                  "/python'); import chuteflow as cd; r = cd.load_run('" + dir.string() +
                  "'); print(r.summary['N'], r.fields['nu'].shape == (len(r.fields.z), "
                  "len(r.fields.y)), r.timeseries['t'][-1], r.final is not None)\"",
              &status);
    ASSERT_EQ(status, 0) << loaded;
    EXPECT_NE(loaded.find(" True 2.0 True"), std::string::npos) << loaded;
    EXPECT_NE(html.find("<th>V_L</th>"), std::string::npos);
}

TEST(Report, SweepFiguresAreImagesInOneHtml) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_report_sweep";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.toml") << "[geometry]\nlength = 6\nwidth = 8\n[run]\nduration = 2\n"
                                        "[output]\nfield_window = 1\nfield_bin = 0.5\n";
    std::ofstream(dir / "sweep.toml")
        << "base = \"base.toml\"\nangles_deg = [25, 40]\nmass_holdups = [2, 4]\n";
    int status = 0;
    const std::string swept =
        shell(kBin + " sweep " + (dir / "sweep.toml").string() + " --out " + (dir / "out").string(),
              &status);
    ASSERT_EQ(status, 0) << swept;
    const std::string out = shell(kBin + " report " + (dir / "out").string(), &status);
    ASSERT_EQ(status, 0) << out;
    for (const char* f : {"phase_diagram.png", "frictions.png", "centre_of_mass.png",
                          "wall_weight_ratio.png", "scaling.png"})
        expect_png(dir / "out" / "report" / f);
    const std::string html = slurp(dir / "out" / "report" / "report.html");
    EXPECT_EQ(count(html, "src='data:image/png;base64,"), 5);
    EXPECT_EQ(count(html, "<td>finished</td>"), 4);
}

TEST(Report, MissingDataIsOneClearError) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_report_empty";
    fs::remove_all(dir);
    fs::create_directories(dir);
    int status = 0;
    const std::string out = shell(kBin + " report " + dir.string(), &status);
    EXPECT_EQ(status, 2);
    EXPECT_EQ(out, "chuteflow: error: " + dir.string() +
                       " holds neither a run (summary.json) nor a sweep (sweep.toml)\n");
    std::ofstream(dir / "summary.json") << "{}\n";
    const std::string partial = shell(kBin + " report " + dir.string(), &status);
    EXPECT_EQ(status, 2);
    EXPECT_EQ(partial, "chuteflow: error: " + (dir / "timeseries.csv").string() + " is missing\n");
}

TEST(Report, AnInstalledBinaryRunsAndReportsFromAnyDirectory) {
    // cmake --install into a fresh prefix; the source tree's scripts hidden from it (its
    // compiled-in fallback) by running from elsewhere with CHUTEFLOW_PYTHON_DIR unset.
    const fs::path prefix = fs::temp_directory_path() / "chuteflow_install";
    const fs::path work = fs::temp_directory_path() / "chuteflow_install_work";
    fs::remove_all(prefix);
    fs::remove_all(work);
    fs::create_directories(work);
    int status = 0;
    const std::string install = shell(std::string(CHUTEFLOW_CMAKE) + " --install " +
                                          CHUTEFLOW_BUILD_DIR + " --prefix " + prefix.string(),
                                      &status);
    ASSERT_EQ(status, 0) << install;
    const fs::path bin = prefix / "bin" / "chuteflow";
    ASSERT_TRUE(fs::exists(bin));
    ASSERT_TRUE(fs::exists(prefix / "share/chuteflow/python/chuteflow_report.py"));
    ASSERT_TRUE(fs::exists(prefix / "share/chuteflow/examples/default.toml"));
    const std::string cd = "cd " + work.string() + " && env -u CHUTEFLOW_PYTHON_DIR ";
    shell(cd + bin.string() + " run " +
              (prefix / "share/chuteflow/examples/default.toml").string() +
              " --set geometry.width=8 --set geometry.length=6 --set run.duration=1 --set "
              "output.field_window=0.5 --out here",
          &status);
    ASSERT_EQ(status, 0);
    const std::string out = shell(cd + bin.string() + " report here", &status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_TRUE(fs::exists(work / "here" / "report" / "report.html"));
}
