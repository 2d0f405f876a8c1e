// Checkpoints and exact resume, through the command line: kills, signals, corruption,
// changed configurations, extension, and a run that blows up.
#include "io/binary_stream.hpp"
#include "io/checkpoint_file.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace {
const fs::path kRoot = fs::temp_directory_path() / "chuteflow_ckpt";

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Result {
    int status;
    std::string output;
};

// Per test: ctest runs the tests of this file in parallel processes.
std::string test_name() {
    return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

Result shell(const std::string& cmd) {
    const fs::path log = kRoot / (test_name() + ".log");
    const int raw = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
    return {WEXITSTATUS(raw), slurp(log)};
}

std::string config(const std::string& extra = "") {
    fs::create_directories(kRoot);
    const fs::path path = kRoot / (test_name() + ".toml");
    std::ofstream(path) << "[geometry]\nlength = 10\nwidth = 10\n[flow]\nangle_deg = 30\n"
                           "mass_holdup = 3\n[run]\nduration = 4\nthreads = 2\n[output]\n"
                           "checkpoint_interval = 0.3\nfield_window = 2\n"
                        << extra;
    return path.string();
}

std::string run_cmd(const fs::path& out, const std::string& extra = "") {
    return std::string(CHUTEFLOW_BINARY) + " run " + config() + " --out " + out.string() + " " +
           extra;
}

// The uninterrupted reference, computed once per test.
const fs::path& reference() {
    static const fs::path dir = [] {
        const fs::path d = kRoot / ("reference_" + test_name());
        fs::remove_all(d);
        EXPECT_EQ(shell(run_cmd(d)).status, 0);
        return d;
    }();
    return dir;
}

void expect_same_results(const fs::path& dir) {
    for (const char* f :
         {"timeseries.csv", "fields.csv", "profile.csv", "base_profile.csv", "summary.json"})
        EXPECT_EQ(slurp(dir / f), slurp(reference() / f)) << f;
}

// Starts a run in the background and signals it `delay_s` after its first time-series row
// (so that slow builds, sanitizers, are interrupted mid-run too).
Result interrupted(const fs::path& out, const char* signal, double delay_s) {
    const std::string rows = (out / "timeseries.csv").string();
    // Built from a std::string: GCC 12 warns (-Wrestrict, a false positive) on "(" + string.
    return shell(std::string("(") + run_cmd(out) + " & pid=$!; while [ \"$(wc -l < " + rows +
                 " 2>/dev/null || echo 0)\" -lt 3 ]; do sleep 0.02; done; sleep " +
                 std::to_string(delay_s) + "; kill -" + signal + " $pid; wait $pid)");
}

// Kills a run (-9) as soon as it has written two checkpoints: whatever the machine's load,
// both checkpoint.bin and checkpoint.prev.bin then exist and the run is not finished (they
// come at t = 0.3 and 0.6 of 4).
void killed_after_two_checkpoints(const fs::path& out) {
    // Both names: between its two renames a checkpoint write holds only checkpoint.prev.bin.
    const std::string both = "[ -f " + (out / "checkpoint.prev.bin").string() + " ] && [ -f " +
                             (out / "checkpoint.bin").string() + " ]";
    shell(std::string("(") + run_cmd(out) + " & pid=$!; until " + both +
          "; do sleep 0.01; done; kill -9 $pid; wait $pid)");
}
} // namespace

TEST(Checkpoint, KillNineAtARandomMomentThenResumeGivesIdenticalFiles) {
    // The moment is a random row of the run's 41 (t = 0.4 to 3.6: past its first checkpoint,
    // at 0.3, and before its end, whatever the machine's speed), so the kill always lands
    // mid-run and the resume continues from a checkpoint.
    std::random_device device;
    std::uniform_int_distribution<int> row(5, 37);
    for (int attempt = 0; attempt < 2; ++attempt) {
        const fs::path dir = kRoot / ("kill9_" + std::to_string(attempt));
        fs::remove_all(dir);
        const int at = row(device);
        SCOPED_TRACE("killed at row " + std::to_string(at));
        const std::string rows = (dir / "timeseries.csv").string();
        const Result killed =
            shell(std::string("(") + run_cmd(dir) + " & pid=$!; while [ \"$(wc -l < " + rows +
                  " 2>/dev/null || echo 0)\" -lt " + std::to_string(at + 1) +
                  " ]; do sleep 0.005; done; kill -9 $pid; wait $pid)");
        EXPECT_EQ(killed.status, 137) << killed.output; // killed, not finished
        EXPECT_FALSE(fs::exists(dir / "performance.json"));
        const Result resumed = shell(run_cmd(dir));
        ASSERT_EQ(resumed.status, 0) << resumed.output;
        EXPECT_NE(resumed.output.find("continuing from the checkpoint"), std::string::npos)
            << resumed.output;
        expect_same_results(dir);
    }
}

TEST(Checkpoint, SigintWritesACheckpointAndExitsThenResumes) {
    const fs::path dir = kRoot / "sigint";
    fs::remove_all(dir);
    const Result r = interrupted(dir, "INT", 0.8);
    EXPECT_EQ(r.status, 130) << r.output;
    EXPECT_NE(r.output.find("checkpoint written"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
    EXPECT_EQ(shell(run_cmd(dir)).status, 0);
    expect_same_results(dir);
}

TEST(Checkpoint, CorruptedCheckpointIsDetectedAndThePreviousOneUsed) {
    const fs::path dir = kRoot / "corrupt";
    fs::remove_all(dir);
    killed_after_two_checkpoints(dir);
    ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
    ASSERT_TRUE(fs::exists(dir / "checkpoint.prev.bin"));
    {
        std::fstream f(dir / "checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(200);
        f.put('\x5a');
    }
    const Result r = shell(run_cmd(dir));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("checksum mismatch"), std::string::npos) << r.output;
    expect_same_results(dir);
}

TEST(Checkpoint, TruncatedCheckpointsAreRefusedAndNothingIsTouched) {
    const fs::path dir = kRoot / "truncated";
    fs::remove_all(dir);
    killed_after_two_checkpoints(dir);
    for (const char* f : {"checkpoint.bin", "checkpoint.prev.bin"})
        if (fs::exists(dir / f)) fs::resize_file(dir / f, fs::file_size(dir / f) / 2);
    const std::string before = slurp(dir / "timeseries.csv");
    const Result r = shell(run_cmd(dir));
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("no valid checkpoint"), std::string::npos) << r.output;
    EXPECT_EQ(slurp(dir / "timeseries.csv"), before);
}

TEST(Checkpoint, AnotherConfigurationIsRefusedNamingTheKey) {
    const fs::path dir = kRoot / "other";
    fs::remove_all(dir);
    ASSERT_EQ(shell(run_cmd(dir, "--set run.duration=0.5")).status, 0);
    const Result r = shell(run_cmd(dir, "--set run.duration=0.5 --set flow.angle_deg=31"));
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("flow.angle_deg differs"), std::string::npos) << r.output;
    EXPECT_EQ(shell(run_cmd(dir, "--set run.duration=0.5 --set flow.angle_deg=31 --fresh")).status,
              0);
}

namespace {
// Runs into `dir` to t = 2 with `first` options, then continues it with the test's
// configuration (to t = 4); true when the continuation ran from t = 2 and ended well.
bool continued_from_t2(const fs::path& dir, const std::string& first) {
    fs::remove_all(dir);
    if (shell(run_cmd(dir, "--set run.duration=2 " + first)).status != 0) return false;
    const Result r = shell(run_cmd(dir));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("continuing from the checkpoint at t = 2"), std::string::npos)
        << r.output;
    return r.status == 0;
}
} // namespace

TEST(Checkpoint, AFinishedRunExtendedWithALongerDurationContinues) {
    const fs::path dir = kRoot / "extend";
    ASSERT_TRUE(continued_from_t2(dir, ""));
    // The trajectory is the same; the averaging window moved with the end of the run.
    EXPECT_EQ(slurp(dir / "timeseries.csv"), slurp(reference() / "timeseries.csv"));
    EXPECT_NE(shell(run_cmd(dir, "--set run.duration=1")).status, 0); // shorter: refused
}

TEST(Checkpoint, AnotherSkinContinuesLikeAnotherThreadCount) {
    // Numerics only: a run started with a fixed skin (the default before the automatic one)
    // continues with the automatic skin; its trajectory then differs from the reference only
    // by rounding (the lists change), so only its continuation is checked.
    const fs::path dir = kRoot / "skin";
    ASSERT_TRUE(continued_from_t2(dir, "--set run.skin=0.1"));
    EXPECT_NE(slurp(dir / "config.toml").find("skin = 0\n"), std::string::npos);
}

TEST(Checkpoint, AnotherFieldWindowIsAcceptedOnlyWithAnotherDuration) {
    // The window moves with the duration (its sums start over), so it may be resized then;
    // at the same duration a new window would need sums the run never kept.
    const fs::path dir = kRoot / "window";
    fs::remove_all(dir);
    ASSERT_EQ(shell(run_cmd(dir, "--set run.duration=1")).status, 0);
    const Result same = shell(run_cmd(dir, "--set run.duration=1 --set output.field_window=0.5"));
    EXPECT_NE(same.status, 0);
    EXPECT_NE(same.output.find("output.field_window differs"), std::string::npos) << same.output;
    const Result longer =
        shell(run_cmd(dir, "--set run.duration=1.5 --set output.field_window=0.5"));
    ASSERT_EQ(longer.status, 0) << longer.output;
    EXPECT_NE(slurp(dir / "config.toml").find("field_window = 0.5"), std::string::npos);
}

TEST(Checkpoint, AWriteThatFailsMidRunStopsWithExit3AndKeepsTheCheckpoint) {
    // A file-size limit (SIGXFSZ ignored, so a write past it fails with EFBIG, as on a full
    // disk) of 250 KiB (bash counts -f in KiB) that timeseries.csv outgrows near t = 2.2,
    // after its first checkpoints.
    const fs::path dir = kRoot / "full";
    fs::remove_all(dir);
    const std::string limited = "bash -c \"trap '' XFSZ; ulimit -f 250; exec " +
                                run_cmd(dir, "--set run.duration=3 --set "
                                             "output.sample_interval=0.002 "
                                             "--set output.checkpoint_interval=0.5") +
                                "\"";
    const Result r = shell(limited);
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("the run stopped: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("timeseries.csv"), std::string::npos) << r.output;
    // The last good checkpoint is intact: without the limit the run continues from it.
    const Result again = shell(run_cmd(dir, "--set run.duration=3 --set "
                                            "output.sample_interval=0.002 --set "
                                            "output.checkpoint_interval=0.5"));
    EXPECT_EQ(again.status, 0) << again.output;
    EXPECT_NE(again.output.find("continuing from the checkpoint"), std::string::npos)
        << again.output;
}

TEST(Checkpoint, RunThatBlowsUpStopsWithItsMessageAndKeepsAValidCheckpoint) {
    const fs::path dir = kRoot / "unstable";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A grain thrown at the base at 150 sqrt(gD): its overlap would pass 0.3 D.
    std::ofstream(dir / "grains.csv") << "x,y,z,vx,vy,vz\n5,5,100,0,0,-150\n2,2,0.5,0,0,0\n";
    std::ofstream(dir / "run.toml")
        << "[geometry]\nlength = 10\nwidth = 10\n[run]\nduration = 2\n"
           "[init]\nfile = \"grains.csv\"\n[output]\ncheckpoint_interval = 0.2\n";
    const std::string cmd = std::string(CHUTEFLOW_BINARY) + " run " + (dir / "run.toml").string() +
                            " --out " + (dir / "run").string();
    const Result r = shell(cmd);
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("raise contact.stiffness or lower run.dt"), std::string::npos)
        << r.output;
    std::string skipped;
    const auto c = chuteflow::io::load_latest_checkpoint((dir / "run").string(), skipped);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(skipped.empty());
    EXPECT_GT(c->engine.step, 0u);
    EXPECT_TRUE(fs::exists(dir / "run" / "timeseries.csv"));
}

namespace {
// Starts `cmd` (a run into `dir`) in the background, sends SIGTERM 0.5 s after it wrote its
// config.toml (it is stepping by then), and returns its output with "rc=<exit status>
// ms=<milliseconds from the signal to its exit>".
Result terminated_mid_run(const std::string& cmd, const fs::path& dir) {
    return shell(std::string("(") + cmd + " & pid=$!; while [ ! -f " +
                 (dir / "config.toml").string() +
                 " ]; do sleep 0.02; done; sleep 0.5; t0=$(date +%s%N); kill -TERM $pid; wait "
                 "$pid; rc=$?; t1=$(date +%s%N); echo \"rc=$rc ms=$(( (t1 - t0) / 1000000 "
                 "))\")");
}
int milliseconds(const Result& r) {
    const auto at = r.output.find("ms=");
    return at == std::string::npos ? -1 : std::stoi(r.output.substr(at + 3));
}
} // namespace

// One sample interval of 1e6 steps (dt 1e-8: 15 s here, minutes under sanitizers): SIGTERM
// in its middle must be answered within a second (StopPoll looks every 0.2 s of wall time).
TEST(Checkpoint, SigtermMidIntervalIsAnsweredWithinASecond) {
    const fs::path dir = kRoot / "prompt";
    fs::remove_all(dir);
    const Result r = terminated_mid_run(
        run_cmd(dir, "--set run.duration=0.01 --set run.dt=1e-8 --set "
                     "output.sample_interval=0.01 --set output.field_window=0.01"),
        dir);
    EXPECT_NE(r.output.find("rc=143 "), std::string::npos) << r.output;
    const int ms = milliseconds(r);
    EXPECT_GE(ms, 0) << r.output;
    EXPECT_LT(ms, 1000) << r.output;
    // Long before the interval's end (t = 0.01); the time may print as 9.2e-05.
    const auto at = r.output.find("interrupted at t = ");
    ASSERT_NE(at, std::string::npos) << r.output;
    EXPECT_LT(std::stod(r.output.substr(at + 19)), 0.005) << r.output;
}

// The checkpoint of a stop between two samples holds the interval's time-series sums: the
// resumed run gives the uninterrupted run's files (an interval of 1e5 steps, 1.4 s here).
TEST(Checkpoint, AStopMidIntervalResumesExactly) {
    const std::string slow = "--set run.duration=0.01 --set run.dt=1e-7 --set "
                             "output.sample_interval=0.01 --set output.field_window=0.01";
    const fs::path ref = kRoot / "mid_reference", dir = kRoot / "mid";
    fs::remove_all(ref);
    fs::remove_all(dir);
    ASSERT_EQ(shell(run_cmd(ref, slow)).status, 0);
    const Result r = terminated_mid_run(run_cmd(dir, slow), dir);
    EXPECT_NE(r.output.find("rc=143 "), std::string::npos) << r.output;
    std::string skipped;
    const auto c = chuteflow::io::load_latest_checkpoint(dir.string(), skipped);
    ASSERT_TRUE(c.has_value());
    EXPECT_GT(c->timeseries_partial.steps, 0u); // taken inside the interval
    EXPECT_LT(c->timeseries_partial.steps, 100000u);
    const Result resumed = shell(run_cmd(dir, slow));
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    for (const char* f :
         {"timeseries.csv", "fields.csv", "profile.csv", "base_profile.csv", "summary.json"})
        EXPECT_EQ(slurp(dir / f), slurp(ref / f)) << f;

    // Its cost is its two segments': the first up to the checkpoint, the second from there to
    // the end, each with its own wall time (2 threads each: the field sums' rounding depends on
    // the thread count, so the files above would differ with another).
    const std::string perf = slurp(dir / "performance.json");
    const std::regex row(R"(\{"from_t": ([^,]+), "to_t": ([^,]+), "steps": (\d+), )"
                         R"("threads": (\d+), "elapsed_s": ([^,]+), "cpu_s": ([^}]+)\})");
    std::vector<std::smatch> rows;
    for (auto it = std::sregex_iterator(perf.begin(), perf.end(), row);
         it != std::sregex_iterator(); ++it)
        rows.push_back(*it);
    ASSERT_EQ(rows.size(), 2u) << perf;
    const double dt = 1e-7;
    EXPECT_EQ(std::stoull(rows[0][3]), c->engine.step) << perf;
    EXPECT_EQ(std::stoull(rows[0][3]) + std::stoull(rows[1][3]), 100000u) << perf;
    EXPECT_NEAR(std::stod(rows[0][2]), static_cast<double>(c->engine.step) * dt, 1e-15) << perf;
    EXPECT_EQ(std::stod(rows[1][1]), std::stod(rows[0][2])) << perf;
    EXPECT_EQ(rows[0][4], "2");
    EXPECT_EQ(rows[1][4], "2");
    const double first = std::stod(rows[0][5]), second = std::stod(rows[1][5]);
    EXPECT_GT(first, 0.25) << perf; // the signal came 0.5 s after config.toml was written
    EXPECT_GT(second, 0.0) << perf;
    const auto number = [&](const std::string& key) {
        return std::stod(perf.substr(perf.find("\"" + key + "\": ") + key.size() + 4));
    };
    EXPECT_NEAR(number("core_s"), 2 * (first + second), 1e-9) << perf;
    // And the CPU time each segment used (two threads: at most twice its wall time; as much as
    // the cores gave it, which on a loaded machine is below its wall time), summed.
    const double cpu_first = std::stod(rows[0][6]), cpu_second = std::stod(rows[1][6]);
    EXPECT_GT(cpu_first, 0.0) << perf;
    EXPECT_LE(cpu_first, 2.0 * first + 0.05) << perf;
    const auto total_cpu = perf.rfind("\"cpu_s\": "); // the run's, after its segments'
    EXPECT_NEAR(std::stod(perf.substr(total_cpu + 9)), cpu_first + cpu_second, 1e-9) << perf;
    EXPECT_EQ(number("unmeasured_steps"), 0.0) << perf;
    // The last segment's wall time includes the final checkpoint and summary: not less than
    // what the run reports as its own.
    EXPECT_GE(second, number("elapsed_s")) << perf;
}

namespace {
chuteflow::io::RunCheckpoint small_checkpoint() {
    chuteflow::io::RunCheckpoint c;
    c.engine.step = 1234;
    c.engine.particles.x = {0.5, 1.5};
    c.end_step = 5000;
    c.timeseries_bytes = 77;
    c.timeseries_partial.sum.base = {1.0, -2.0, 3.5};
    c.timeseries_partial.sum.right = {0.0, 7.25, 0.0};
    c.timeseries_partial.steps = 321;
    return c;
}
} // namespace

TEST(CheckpointFormat, TheIntervalSumsRoundTrip) {
    const auto c =
        chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(small_checkpoint()));
    EXPECT_EQ(c.engine.step, 1234u);
    EXPECT_EQ(c.timeseries_bytes, 77u);
    EXPECT_EQ(c.timeseries_partial.steps, 321u);
    EXPECT_EQ(c.timeseries_partial.sum.base.z, 3.5);
    EXPECT_EQ(c.timeseries_partial.sum.right.y, 7.25);
    EXPECT_EQ(c.timeseries_partial.sum.left.x, 0.0);
}

// The run's segments travel through the checkpoint; a version 5 checkpoint (before them) reads
// with one unmeasured segment from step 0 to its own, or none at step 0.
TEST(CheckpointFormat, TheRunSegmentsRoundTrip) {
    using chuteflow::io::RunSegment;
    chuteflow::io::RunCheckpoint c = small_checkpoint();
    c.segments = {
        {.from_step = 0, .to_step = 1000},
        {.from_step = 1000, .to_step = 1234, .threads = 2, .elapsed_s = 3.25, .cpu_s = 5.5}};
    const auto back = chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(c));
    EXPECT_EQ(back.segments, c.segments);
    // Before version 10 a segment had no CPU time: it reads as not measured.
    const auto v9 = chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(c, 9));
    EXPECT_EQ(v9.segments[1].cpu_s, -1.0);
    EXPECT_EQ(v9.segments[1].elapsed_s, 3.25);
    EXPECT_FALSE(back.segments[0].measured());
    EXPECT_TRUE(back.segments[1].measured());
    const auto v5 = chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(c, 5));
    EXPECT_EQ(v5.segments,
              (std::vector<chuteflow::io::RunSegment>{{.from_step = 0, .to_step = 1234}}));
    c.engine.step = 0;
    EXPECT_TRUE(
        chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(c, 5)).segments.empty());
}

// Checkpoints of older builds still read: version 2 (taken at samples, without the interval
// sums) and 3 (without the bumpy base's slots) with those empty; a version from the future is
// refused by name.
TEST(CheckpointFormat, TheAutomaticSkinRoundTrips) {
    chuteflow::io::RunCheckpoint c = small_checkpoint();
    c.engine.list_skin = 0.287;
    c.engine.built_at = 1200;
    const auto back = chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(c));
    EXPECT_EQ(back.engine.list_skin, 0.287);
    EXPECT_EQ(back.engine.built_at, 1200u);
    // A version 4 checkpoint (a fixed skin's run) reads with the run's skin, built now.
    const auto v4 = chuteflow::io::decode_checkpoint(chuteflow::io::encode_checkpoint(c, 4));
    EXPECT_EQ(v4.engine.list_skin, 0.0);
    EXPECT_EQ(v4.engine.built_at, v4.engine.step);
}

TEST(CheckpointFormat, OlderVersionsReadWithTheirMissingPartsEmpty) {
    for (std::uint32_t version : {2u, 3u}) {
        const auto c = chuteflow::io::decode_checkpoint(
            chuteflow::io::encode_checkpoint(small_checkpoint(), version));
        EXPECT_EQ(c.engine.step, 1234u) << version;
        EXPECT_EQ(c.timeseries_bytes, 77u) << version;
        EXPECT_EQ(c.engine.particles.x, small_checkpoint().engine.particles.x) << version;
        EXPECT_EQ(c.timeseries_partial.steps, version >= 3 ? 321u : 0u) << version;
        for (const auto& b : c.engine.boundary_history.base_grain) EXPECT_TRUE(b.empty());
    }
    std::string bytes = chuteflow::io::encode_checkpoint(small_checkpoint());
    std::string later = bytes.substr(0, bytes.size() - 8);
    const std::uint32_t future = chuteflow::io::kCheckpointVersion + 1;
    std::memcpy(later.data() + 8, &future, sizeof(future));
    const std::uint64_t sum = chuteflow::io::fnv1a(later.data(), later.size());
    later.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
    const std::string name = "version " + std::to_string(future);
    try {
        chuteflow::io::decode_checkpoint(later);
        ADD_FAILURE() << name << " was read";
    } catch (const chuteflow::io::CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
}

// A bumpy base's contact histories (the wall slots) travel through the checkpoint: a run
// continued from one gives the uninterrupted run's time series byte for byte.
TEST(Checkpoint, ABumpyBaseRunContinuesExactly) {
    const std::string bumpy = "--set base.kind=\\\"bumpy\\\" --set output.field_window=0.5 ";
    const fs::path straight = kRoot / "bumpy_straight", split = kRoot / "bumpy_split";
    fs::remove_all(straight);
    fs::remove_all(split);
    ASSERT_EQ(shell(run_cmd(straight, bumpy + "--set run.duration=2")).status, 0);
    ASSERT_EQ(shell(run_cmd(split, bumpy + "--set run.duration=1")).status, 0);
    const Result r = shell(run_cmd(split, bumpy + "--set run.duration=2"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("continuing from the checkpoint at t = 1"), std::string::npos)
        << r.output;
    EXPECT_EQ(slurp(split / "timeseries.csv"), slurp(straight / "timeseries.csv"));
}
