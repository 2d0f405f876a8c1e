// Snapshots read back by an independent XML reader (tests/read_snapshots.py).
#include "io/vtp_writer.hpp"
#include "process.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using chuteflow::testing::count;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

const std::string kRun = std::string(CHUTEFLOW_BINARY) + " run " + CHUTEFLOW_SOURCE_DIR +
                         "/examples/default.toml --fresh --set geometry.width=10 --set "
                         "geometry.length=6 --set flow.angle_deg=20 --set "
                         "output.snapshot_interval=1 --set output.field_window=1 ";

} // namespace

TEST(Snapshots, ReadBackWithTheirGrainsVelocitiesAndContacts) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_snapshots";
    fs::remove_all(dir);
    int status = 0;
    const std::string log = shell(kRun + "--set run.duration=3 --out " + dir.string(), &status);
    ASSERT_EQ(status, 0) << log;
    const std::string json = shell("/usr/bin/python3 " + std::string(CHUTEFLOW_SOURCE_DIR) +
                                       "/tests/read_snapshots.py " + dir.string() + " 6",
                                   &status);
    ASSERT_EQ(status, 0) << json;
    // t = 0, 1, 2, 3; 5 * 6 * 6 * 10 / pi = 573 grains in id order, each with its contacts
    // equal to an O(N^2) count of overlapping pairs.
    EXPECT_EQ(count(json, "\"points\": 573"), 4) << json;
    EXPECT_EQ(count(json, "\"ids_in_order\": true"), 4);
    EXPECT_EQ(count(json, "\"coordination_matches\": true"), 4);
    EXPECT_EQ(count(json, "\"mean_radius\": 0.5"), 4);
    EXPECT_EQ(count(json, "\"spin_shape\": [573, 3]"), 4);
    EXPECT_NE(json.find("\"time\": 3.0, \"field_time\": 3.0"), std::string::npos);
    // The lattice starts without contacts (its spacings exceed D); grains collapse into
    // contact.
    EXPECT_NE(json.find("\"mean_coordination\": 0.0,"), std::string::npos);
    std::smatch m;
    std::string last = json.substr(json.rfind("\"time\""));
    ASSERT_TRUE(std::regex_search(last, m, std::regex("\"mean_coordination\": ([0-9.e+-]+)")));
    EXPECT_GT(std::stod(m[1].str()), 0.3);
    // The mean streamwise velocity equals the time series' vx_mean at t = 3.
    ASSERT_TRUE(std::regex_search(last, m, std::regex("\"mean_velocity\": \\[([0-9.e+-]+)")));
    const std::string ts = slurp(dir / "timeseries.csv");
    const std::string last_row = ts.substr(ts.rfind('\n', ts.size() - 2) + 1);
    const double vx_mean = std::stod(last_row.substr(last_row.find(',') + 1));
    EXPECT_NEAR(std::stod(m[1].str()), vx_mean, 1e-12 * std::abs(vx_mean) + 1e-15);
}

// A bumpy base's glued grains follow the grains, marked glued = 1, resting on the plane and
// still: round(0.80 * 6 * 10 / (pi / 4)) = 61 of them under the 573 grains.
TEST(Snapshots, MarkTheGluedGrainsOfABumpyBase) {
    const fs::path dir = fs::temp_directory_path() / "chuteflow_snapshots_bumpy";
    fs::remove_all(dir);
    int status = 0;
    const std::string log = shell(
        kRun + "--set run.duration=1 --set base.kind=\\\"bumpy\\\" --out " + dir.string(), &status);
    ASSERT_EQ(status, 0) << log;
    const std::string json = shell("/usr/bin/python3 " + std::string(CHUTEFLOW_SOURCE_DIR) +
                                       "/tests/read_snapshots.py " + dir.string() + " 6",
                                   &status);
    ASSERT_EQ(status, 0) << json;
    EXPECT_EQ(count(json, "\"points\": 573"), 2) << json;
    EXPECT_EQ(count(json, "\"ids_in_order\": true"), 2);
    EXPECT_EQ(count(json, "\"glued\": 61"), 2) << json;
    EXPECT_EQ(count(json, "\"glued_on_the_plane\": true"), 2);
    EXPECT_EQ(count(json, "\"glued_still\": true"), 2);
}

TEST(Snapshots, AContinuedRunWritesTheSameSnapshots) {
    const fs::path whole = fs::temp_directory_path() / "chuteflow_snapshots_whole";
    const fs::path parts = fs::temp_directory_path() / "chuteflow_snapshots_parts";
    fs::remove_all(whole);
    fs::remove_all(parts);
    int status = 0;
    shell(kRun + "--set run.duration=3 --out " + whole.string(), &status);
    ASSERT_EQ(status, 0);
    // 2 then extended to 3 (the run continues from its final checkpoint).
    shell(kRun + "--set run.duration=2 --out " + parts.string(), &status);
    ASSERT_EQ(status, 0);
    const std::string again = std::string(CHUTEFLOW_BINARY) + " run " + CHUTEFLOW_SOURCE_DIR +
                              "/examples/default.toml --set geometry.width=10 --set "
                              "geometry.length=6 --set flow.angle_deg=20 --set "
                              "output.snapshot_interval=1 --set output.field_window=1 "
                              "--set run.duration=3 --out " +
                              parts.string();
    shell(again, &status);
    ASSERT_EQ(status, 0);
    // Every snapshot snapshots.pvd lists (t = 0 to 3: four), none of them empty.
    const std::string pvd = slurp(whole / "snapshots" / "snapshots.pvd");
    ASSERT_FALSE(pvd.empty());
    EXPECT_EQ(pvd, slurp(parts / "snapshots" / "snapshots.pvd"));
    std::vector<std::string> files;
    for (auto at = pvd.find("file=\""); at != std::string::npos; at = pvd.find("file=\"", at + 1))
        files.push_back(pvd.substr(at + 6, pvd.find('"', at + 6) - at - 6));
    EXPECT_EQ(files.size(), 4u) << pvd;
    for (const std::string& f : files) {
        const std::string a = slurp(whole / "snapshots" / f);
        EXPECT_FALSE(a.empty()) << f;
        EXPECT_EQ(a, slurp(parts / "snapshots" / f)) << f;
    }
}

TEST(Snapshots, PositionsAreWrappedIntoThePeriodicCell) {
    // Grains that strayed out of [0, L) between rebuilds (x = -0.5, 21.5, and one a hair
    // below 0, which a plain wrap rounds to exactly L) are written inside the cell: the
    // snapshot is the one of the same grains placed in the cell.
    const chuteflow::core::Channel channel{20.0, 10.0, false};
    chuteflow::core::Particles out, in;
    out.add(-0.5, 2.0, 1.0, 0, 0, 0, 0, 0, 0, 1.0);
    out.add(21.5, 3.0, 1.0, 0, 0, 0, 0, 0, 0, 1.0);
    out.add(-1e-17, 4.0, 1.0, 0, 0, 0, 0, 0, 0, 1.0);
    in.add(19.5, 2.0, 1.0, 0, 0, 0, 0, 0, 0, 1.0);
    in.add(1.5, 3.0, 1.0, 0, 0, 0, 0, 0, 0, 1.0);
    in.add(0.0, 4.0, 1.0, 0, 0, 0, 0, 0, 0, 1.0);
    const std::vector<std::uint32_t> contacts(3, 0);
    EXPECT_EQ(chuteflow::io::vtp_snapshot(out, contacts, 1.0, channel),
              chuteflow::io::vtp_snapshot(in, contacts, 1.0, channel));
}
