// What a run guarantees under hostile use (README, "What a run guarantees"): one writer per
// directory, a resume checked against the checkpoint's own physics, temporary files never
// followed through a symlink, SIGHUP answered with a checkpoint, bounded counts refused by name,
// usage errors as bad input. Each test fails without its guard.
#include "process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using chuteflow::testing::Result;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

namespace {

const fs::path kRoot = fs::temp_directory_path() / "chuteflow_hostile";

std::string test_name() {
    return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

// A small run (6 x 8 channel, H 2: 183 grains, one thread) of `duration`, in its own folder.
fs::path config(double duration, const std::string& extra = "") {
    fs::create_directories(kRoot);
    const fs::path path = kRoot / (test_name() + ".toml");
    std::ofstream(path) << "[geometry]\nlength = 6\nwidth = 8\n[flow]\nangle_deg = 25\n"
                           "mass_holdup = 2\n[run]\nthreads = 1\nduration = "
                        << duration << "\n[output]\nfield_window = 1\ncheckpoint_interval = 0.5\n"
                        << extra;
    return path;
}

std::string run_cmd(const fs::path& cfg, const fs::path& out, const std::string& extra = "") {
    return std::string(CHUTEFLOW_BINARY) + " run " + cfg.string() + " --out " + out.string() + " " +
           extra;
}

// The rows of a time series and whether its times increase strictly.
std::pair<int, bool> rows_of(const fs::path& csv) {
    std::istringstream in(slurp(csv));
    std::string line;
    std::getline(in, line);
    int rows = 0;
    double last = -1;
    bool increasing = true;
    while (std::getline(in, line)) {
        const double t = std::stod(line.substr(0, line.find(',')));
        increasing = increasing && t > last;
        last = t;
        ++rows;
    }
    return {rows, increasing};
}

} // namespace

TEST(Hostile, ASecondRunIntoABusyDirectoryIsRefusedAndTheFirstIsUnharmed) {
    const fs::path out = kRoot / "busy";
    fs::remove_all(out);
    const fs::path cfg = config(20);
    // The second starts once the first has written its first rows (of 201: it is still
    // running, a second or more).
    const Result r =
        shell(std::string("(") + run_cmd(cfg, out) + " > " + (kRoot / "first.log").string() +
              " 2>&1 & pid=$!; while [ \"$(wc -l < " + (out / "timeseries.csv").string() +
              " 2>/dev/null || echo 0)\" -lt 3 ]; do sleep 0.02; done; " + run_cmd(cfg, out) +
              "; echo second=$?; wait $pid; echo first=$?)");
    EXPECT_NE(r.output.find("chuteflow: error: --out " + out.string() +
                            ": another chuteflow run is writing it"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("second=2"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("first=0"), std::string::npos) << r.output;
    const auto [rows, increasing] = rows_of(out / "timeseries.csv");
    EXPECT_EQ(rows, 201); // t = 0 to 20 every 0.1, one writer
    EXPECT_TRUE(increasing);
    // Released at the end: the same command now continues (finds it finished) with exit 0.
    EXPECT_EQ(shell(run_cmd(cfg, out)).status, 0);
}

TEST(Hostile, AResumeIsCheckedAgainstTheCheckpointNotAnEditedConfig) {
    const fs::path out = kRoot / "edited";
    fs::remove_all(out);
    const fs::path cfg = config(1);
    ASSERT_EQ(shell(run_cmd(cfg, out)).status, 0);
    // Edit the directory's config.toml and the configuration alike: only the checkpoint
    // still knows what was simulated.
    const auto edit = [&](const std::string& from, const std::string& to) {
        for (const fs::path& f : {out / "config.toml", cfg}) {
            std::string text = slurp(f);
            text.replace(text.find(from), from.size(), to);
            std::ofstream(f) << text;
        }
    };
    edit("mass_holdup = 2", "mass_holdup = 4");
    Result r = shell(run_cmd(cfg, out, "--set run.duration=2"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("its checkpoint holds 183 grains, the configuration 367"),
              std::string::npos)
        << r.output;
    edit("mass_holdup = 4", "mass_holdup = 2");
    // The same grains, another wall friction: config.toml edited to agree with the request.
    std::string text = slurp(out / "config.toml");
    text.replace(text.find("friction = 0.596"), 16, "friction = 0.5");
    std::ofstream(out / "config.toml") << text;
    r = shell(run_cmd(cfg, out, "--set run.duration=2 --set wall.friction=0.5"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("its checkpoint was made with another configuration (wall.friction "
                            "differs)"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(slurp(out / "summary.json").empty()); // nothing lost
}

TEST(Hostile, SymlinksAtTemporaryNamesAreNeverFollowed) {
    const fs::path out = kRoot / "links", victim = kRoot / "victim.txt";
    fs::remove_all(out);
    fs::create_directories(out);
    std::ofstream(victim) << "precious\n";
    for (const char* name : {"summary.json.tmp", "fields.csv.tmp", "fields.h5.tmp",
                             "checkpoint.new.bin.tmp", "config.toml.tmp"})
        fs::create_symlink(victim, out / name);
    ASSERT_EQ(shell(run_cmd(config(1), out)).status, 0);
    EXPECT_EQ(slurp(victim), "precious\n");
    EXPECT_FALSE(slurp(out / "summary.json").empty());
}

TEST(Hostile, SighupIsAnsweredWithACheckpointLikeSigterm) {
    const fs::path out = kRoot / "hangup";
    fs::remove_all(out);
    const fs::path cfg = config(6);
    const Result r = shell(std::string("(") + run_cmd(cfg, out) +
                           " & pid=$!; while [ \"$(wc -l < " + (out / "timeseries.csv").string() +
                           " 2>/dev/null || echo 0)\" -lt 5 ]; do sleep 0.02; done; kill -HUP "
                           "$pid; wait $pid; echo rc=$?)");
    EXPECT_NE(r.output.find("rc=129"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("checkpoint written"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
    const Result resumed = shell(run_cmd(cfg, out));
    EXPECT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("continuing from the checkpoint"), std::string::npos);
}

TEST(Hostile, UnboundedCountsAndBinsAreRefusedByName) {
    const fs::path cfg = config(1);
    const auto refusal = [&](const std::string& set) {
        const fs::path out = kRoot / "bounds";
        fs::remove_all(out);
        const Result r = shell(run_cmd(cfg, out, set));
        EXPECT_EQ(r.status, 2) << set << ": " << r.output;
        EXPECT_FALSE(fs::exists(out)) << set; // nothing written
        return r.output;
    };
    EXPECT_NE(refusal("--set output.sample_interval=1e-9")
                  .find("output.sample_interval: 1e-09 over run.duration 1 gives 1e+09 rows"),
              std::string::npos);
    EXPECT_NE(refusal("--set run.duration=1e300").find("gives 1e+301 rows"), std::string::npos);
    // Counts that would overflow are refused as numbers, not printed wrapped.
    EXPECT_NE(refusal("--set run.duration=2000 --set run.dt=1e-9")
                  .find("run.duration: 2e+12 steps of 1e-09"),
              std::string::npos);
    EXPECT_NE(refusal("--set output.field_bin=1e-4").find("output.field_bin: must be at least"),
              std::string::npos);
}

TEST(Hostile, AnInitFileThatIsNoCsvIsRefusedWithoutReadingItWhole) {
    const fs::path file = kRoot / "not_csv.csv";
    fs::create_directories(kRoot);
    std::ofstream(file) << std::string(1 << 20, 'x'); // 1 MB, no line break
    const fs::path cfg = kRoot / "init.toml";
    std::ofstream(cfg) << "[geometry]\nlength = 6\nwidth = 8\n[init]\nfile = \"" << file.string()
                       << "\"\n";
    const Result r = shell(run_cmd(cfg, kRoot / "init_out"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("row 1: longer than 4096 characters: not a CSV row"), std::string::npos)
        << r.output;
}

TEST(Hostile, UsageErrorsAreBadInputInOneLine) {
    const std::string bin = CHUTEFLOW_BINARY;
    for (const std::string args :
         {" run", " sweep x.toml --jobs 0", " bench --time-scale -1", " run a.toml --nonsense"}) {
        const Result r = shell(bin + args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
        EXPECT_EQ(r.output.rfind("chuteflow: error: ", 0), 0u) << args << ": " << r.output;
        EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << args << ": " << r.output;
        EXPECT_LT(r.output.size(), 200u) << args << ": " << r.output;
    }
    EXPECT_EQ(shell(bin + " run --help").status, 0);
}

TEST(Hostile, AGrainFarAboveTheBaseNeitherCrashesNorFillsTheDisk) {
    // Its maps stop at z = 1e4 D (the cell grid already caps its layers): 2 grains, one of
    // them at z = 1e20, run for 1 and write tens of MB, not gigabytes (it crashed before).
    const fs::path file = kRoot / "high.csv", out = kRoot / "high";
    fs::remove_all(out);
    fs::create_directories(kRoot);
    std::ofstream(file) << "x,y,z,vx,vy,vz\n1,1,0.5,0,0,0\n3,3,1e20,0,0,0\n";
    const fs::path cfg = kRoot / "high.toml";
    std::ofstream(cfg) << "[geometry]\nlength = 6\nwidth = 8\n[init]\nfile = \"" << file.string()
                       << "\"\n[run]\nduration = 1\nthreads = 1\n";
    const Result r = shell(run_cmd(cfg, out));
    ASSERT_EQ(r.status, 0) << r.output;
    std::uintmax_t bytes = 0;
    for (const auto& f : fs::directory_iterator(out)) bytes += f.file_size();
    EXPECT_LT(bytes, 100u << 20);
    // Files written through a temporary keep the usual mode.
    EXPECT_EQ(fs::status(out / "fields.h5").permissions() & fs::perms::others_read,
              fs::perms::others_read);
}

TEST(Hostile, DamagedFilesAreNamedNotAveragedOrTracedBack) {
    const fs::path out = kRoot / "damaged";
    fs::remove_all(out);
    ASSERT_EQ(shell(run_cmd(config(1), out)).status, 0);
    const std::string bin = CHUTEFLOW_BINARY;
    // Without fields.csv analyze says why the regime is null.
    const fs::path bare = kRoot / "bare";
    fs::remove_all(bare);
    fs::create_directories(bare);
    for (const char* f : {"config.toml", "timeseries.csv"}) fs::copy_file(out / f, bare / f);
    Result r = shell(bin + " analyze " + bare.string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("has no fields.csv: the regime is not classified"), std::string::npos)
        << r.output;
    EXPECT_NE(slurp(bare / "summary.json").find("\"regime\": null"), std::string::npos);
    // A value that is not finite in the time series: refused by its row, the summary kept.
    std::string ts = slurp(bare / "timeseries.csv");
    const auto third = ts.find('\n', ts.find('\n', ts.find('\n') + 1) + 1) + 1; // row 4
    ts.replace(third, ts.find(',', third) - third, "nan");
    std::ofstream(bare / "timeseries.csv") << ts;
    const std::string summary = slurp(bare / "summary.json");
    r = shell(bin + " analyze " + bare.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("timeseries.csv: row 4: t is not a finite number"), std::string::npos)
        << r.output;
    EXPECT_EQ(slurp(bare / "summary.json"), summary);
    // report on a garbled fields.csv: one line naming the directory, no traceback.
    std::ofstream(out / "fields.csv") << "y,z,nu\n0.5,0.5,0.1\n1.5,0.5\nabc,def,ghi\n";
    r = shell(bin + " report " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("error: " + out.string() + ": its files cannot be read"),
              std::string::npos)
        << r.output;
    // --version into a full device: the failed write is an error.
    EXPECT_EQ(shell(bin + " --version > /dev/full").status, 3);
}

TEST(Hostile, AnUnwritableDirectoryIsBadInputAndNothingRuns) {
    // An existing directory that cannot be written (immutable: root writes through the mode
    // bits) is refused before the run starts, exit 2 (it was 3, "the run stopped").
    const fs::path out = kRoot / "immutable";
    fs::remove_all(out);
    fs::create_directories(out);
    if (shell("chattr +i " + out.string()).status != 0)
        GTEST_SKIP() << "chattr +i is not supported on " << kRoot << "'s file system";
    const Result r = shell(run_cmd(config(1), out));
    shell("chattr -i " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("run.lock: cannot be opened"), std::string::npos) << r.output;
}
