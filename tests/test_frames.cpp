// The time-resolved maps (output.frame_interval, frames.bin): one frame per interval over the
// averaging window, their mean the window's maps, resumed exactly.
#include "io/csv_reader.hpp"
#include "io/frame_file.hpp"
#include "process.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using chuteflow::testing::Result;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

namespace {
const fs::path kRoot = fs::temp_directory_path() / "chuteflow_frames";

// 8 x 8 channel at 30 deg, H 2, 3 sqrt(D/g), maps averaged over the last 1 in 0.5 D bins,
// a frame at every sample (0.1).
std::string run_cmd(const fs::path& out, const std::string& extra = "") {
    fs::create_directories(kRoot);
    const fs::path cfg = kRoot / "frames.toml";
    std::ofstream(cfg) << "[geometry]\nlength = 8\nwidth = 8\n[flow]\nangle_deg = 30\n"
                          "mass_holdup = 2\n[run]\nduration = 3\nthreads = 1\n[output]\n"
                          "field_window = 1\nfield_bin = 0.5\nframe_interval = 0.1\n"
                          "checkpoint_interval = 0.5\n";
    return std::string(CHUTEFLOW_BINARY) + " run " + cfg.string() + " --out " + out.string() + " " +
           extra;
}

std::vector<chuteflow::io::Frame> frames_of(const fs::path& dir) {
    return chuteflow::io::parse_frames(slurp(dir / chuteflow::io::kFramesFile), "frames.bin");
}
} // namespace

TEST(Frames, OneAFrameIntervalOverTheWindowAndTheirMeanIsTheWindowsMap) {
    const fs::path out = kRoot / "whole";
    fs::remove_all(out);
    ASSERT_EQ(shell(run_cmd(out)).status, 0);
    const auto frames = frames_of(out);
    // The window [2, 3] holds 11 samples: t = 2.0, 2.1, ..., 3.0.
    ASSERT_EQ(frames.size(), 11u);
    EXPECT_NEAR(frames.front().t, 2.0, 1e-9);
    EXPECT_NEAR(frames.back().t, 3.0, 1e-9);
    // With a frame at every sample, the frames' mean volume fraction is the window's nu
    // (the same samples, each frame's nu its sample's), to float32 rounding.
    const auto fields = chuteflow::io::read_csv_columns((out / "fields.csv").string());
    const auto& nu = fields.at("nu");
    const std::size_t ny = 16;
    double worst = 0;
    for (std::size_t k = 0; k < nu.size(); ++k) {
        double mean = 0;
        for (const auto& f : frames)
            if (k < f.maps.bins.nu.size()) mean += f.maps.bins.nu[k];
        mean /= static_cast<double>(frames.size());
        worst = std::max(worst, std::abs(mean - nu[k]));
    }
    EXPECT_EQ(frames.front().maps.ny, ny);
    EXPECT_LT(worst, 1e-6);
    // A frame of a dense flow has grains: some bin near the base above nu = 0.3.
    EXPECT_GT(
        *std::max_element(frames.front().maps.bins.nu.begin(), frames.front().maps.bins.nu.end()),
        0.3);
}

TEST(Frames, AResumedRunWritesTheSameFrames) {
    const fs::path whole = kRoot / "reference", cut = kRoot / "cut";
    fs::remove_all(whole);
    fs::remove_all(cut);
    ASSERT_EQ(shell(run_cmd(whole)).status, 0);
    // Killed (-9) inside the window (t >= 2.3: past the checkpoint at 2.0, with 0.7 of the run
    // left, room for a poller on a loaded machine), then resumed.
    shell(std::string("(") + run_cmd(cut) + " & pid=$!; while [ \"$(wc -l < " +
          (cut / "timeseries.csv").string() + " 2>/dev/null || echo 0)\" -lt 25 ]; do sleep " +
          "0.005; done; kill -9 $pid; wait $pid)");
    EXPECT_FALSE(fs::exists(cut / "performance.json"));
    ASSERT_EQ(shell(run_cmd(cut)).status, 0);
    EXPECT_EQ(slurp(cut / "frames.bin"), slurp(whole / "frames.bin"));
    EXPECT_FALSE(slurp(whole / "frames.bin").empty());
}

TEST(Frames, AFrameIntervalMustBeAMultipleOfTheSampleInterval) {
    const Result r = shell(run_cmd(kRoot / "bad", "--set output.frame_interval=0.15"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("output.frame_interval: 0.15 must be a multiple of "
                            "output.sample_interval (0.1)"),
              std::string::npos)
        << r.output;
}
