// run.stop_when_known's rule (analysis/stop_rule.hpp) on synthetic series, its record
// (stop.toml), and a run that stops by it.
#include "analysis/stop_rule.hpp"
#include "analysis/summary.hpp"
#include "io/checkpoint_file.hpp"
#include "io/csv_reader.hpp"
#include "io/stop_record.hpp"
#include "process.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

using namespace chuteflow;
using namespace chuteflow::analysis;

namespace {

// A flow of `grains` saturating as V = V_L (1 - exp(-t / tau)) (the paper's law from rest),
// with white noise of relative size `noise` on V and on the energy (N V^2 / 2), sampled
// every 0.1.
struct Series {
    std::vector<double> t, v, ke;
    std::size_t grains = 10000;
    EnergySeries upto(std::size_t rows) const { return EnergySeries{t, ke, v, grains}.first(rows); }
};

Series saturation(double v_limit, double tau, double span, double noise, unsigned seed = 1) {
    Series s;
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (std::size_t k = 0; k * 0.1 <= span + 1e-9; ++k) {
        const double t = 0.1 * static_cast<double>(k);
        const double v = v_limit * (1.0 - std::exp(-t / tau)) + noise * v_limit * n(rng);
        s.t.push_back(t);
        s.v.push_back(v);
        s.ke.push_back(0.5 * static_cast<double>(s.grains) * v * v * (1.0 + noise * n(rng)) + 1.0);
    }
    return s;
}

// The first test time (every kSteadyTestEvery rows) at which the series saturates.
double first_saturation(const Series& s, bool* at_rest = nullptr) {
    for (std::size_t k = 0; k < s.t.size(); k += kSteadyTestEvery) {
        const SaturationTest r = test_saturation(s.upto(k + 1));
        if (r.saturated) {
            if (at_rest) *at_rest = r.at_rest;
            return s.t[k];
        }
    }
    return NAN;
}

Estimate known(double value, double error) {
    return {value, error};
}

WindowEvidence evidence_within_targets() {
    WindowEvidence e;
    e.window = 100;
    e.vx_mean = known(30.0, 0.05);
    e.mu_b = known(0.45, 0.001);
    e.mu_w = known(0.40, 0.002);
    e.wall_weight_ratio = known(-0.008, 0.0003);
    e.com_z = known(12.0, 0.05);
    e.first_half = e.second_half = "C";
    e.vx_first_half = 29.9;
    e.vx_second_half = 30.1;
    return e;
}

} // namespace

TEST(StopRule, SaturationIsSeenWhenTheTransientLeftIsBelowHalfTheVelocityTarget) {
    // The transient left at t is V_L exp(-t / tau); it is below 0.5 x 1 % of V_L from
    // t = tau ln 200 = 5.30 tau. With 0.5 % noise the fit's V_L and tau carry errors of a
    // few 1e-4 relative, so the first test time that passes lies within 2 % of it (and the
    // test runs every 1 sqrt(D/g)).
    for (double tau : {30.0, 100.0, 250.0}) {
        const Series s = saturation(30.0, tau, 8.0 * tau, 0.005);
        const double expected = tau * std::log(1.0 / (kTransientFraction * kTargetVxRelative));
        const double seen = first_saturation(s);
        ASSERT_FALSE(std::isnan(seen)) << tau;
        EXPECT_NEAR(seen, expected, 0.02 * expected + 1.0) << "tau " << tau;
    }
}

TEST(StopRule, AFlowStillAcceleratingIsNeverSaturated) {
    // tau = 2000 over 600: the fit sees no saturation (tau beyond the span) and the velocity
    // rises 2.5 % over every 50: its halves disagree.
    const Series s = saturation(30.0, 2000.0, 600.0, 0.002);
    EXPECT_TRUE(std::isnan(first_saturation(s)));
}

TEST(StopRule, AFlowWithoutTransientSaturatesOnceTheTrendWindowHasPassed) {
    // A start from a developed state: V constant with noise from t = 0.
    Series s;
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    for (std::size_t k = 0; k <= 2000; ++k) {
        const double v = 40.0 * (1.0 + 0.003 * n(rng));
        s.t.push_back(0.1 * static_cast<double>(k));
        s.v.push_back(v);
        s.ke.push_back(0.5 * 1e4 * v * v);
    }
    const double seen = first_saturation(s);
    EXPECT_GE(seen, kSaturationTrendWindow);
    EXPECT_LE(seen, kSaturationTrendWindow + 1.0);
}

TEST(StopRule, ABedAtRestIsSeenAsRest) {
    // Every grain below the rest bound (1e-6 mgD each) and no creep, from t = 0: rest is
    // seen once kRestWindow has passed.
    Series s;
    s.grains = 1000;
    for (std::size_t k = 0; k <= 1000; ++k) {
        s.t.push_back(0.1 * static_cast<double>(k));
        s.v.push_back(1e-9);
        s.ke.push_back(1e-5);
    }
    bool at_rest = false;
    EXPECT_DOUBLE_EQ(first_saturation(s, &at_rest), kRestWindow);
    EXPECT_TRUE(at_rest);
    StopState state;
    ASSERT_TRUE(look_for_saturation(state, s.upto(501)));
    EXPECT_TRUE(state.at_rest);
    EXPECT_DOUBLE_EQ(state.window_end() - state.saturated_at, kRestAveraging);
    judge(state, {}); // a bed at rest stops after its averaging, whatever the verdict
    EXPECT_EQ(state.reason, StopReason::rest);
}

TEST(StopRule, AWindowIsKnownWhenEveryTargetIsMetAndBothHalvesAgree) {
    const WindowVerdict ok = judge_window(evidence_within_targets());
    EXPECT_TRUE(ok.known) << ok.unmet;
    EXPECT_EQ(ok.unmet, "");

    WindowEvidence e = evidence_within_targets();
    e.second_half = "A";
    EXPECT_EQ(judge_window(e).unmet, "regime_halves");
    e = evidence_within_targets();
    e.vx_second_half = 30.35; // the halves 0.45 apart, more than 1 % of 30: still creeping
    EXPECT_EQ(judge_window(e).unmet, "vx_halves");
    e = evidence_within_targets();
    e.vx_mean.error = 0.31; // above 1 % of 30
    e.mu_w.error = 0.006;
    EXPECT_EQ(judge_window(e).unmet, "vx_mean, mu_w");
    e = evidence_within_targets();
    e.wall_weight_ratio.error = NAN; // too few samples to tell: not known
    EXPECT_EQ(judge_window(e).unmet, "wall_weight_ratio");
    e = evidence_within_targets();
    e.mu_w = known(NAN, NAN); // no side walls (periodic_y): nothing to know of mu_w
    EXPECT_TRUE(judge_window(e).known);
    e = evidence_within_targets();
    e.com_z = known(1.0, 0.015); // below 2 D the absolute target (0.02 D) holds
    EXPECT_TRUE(judge_window(e).known);
    e.vx_mean = known(0.5, 0.009); // slower than 1: 0.01 absolute
    e.vx_first_half = 0.495;
    e.vx_second_half = 0.504;
    EXPECT_TRUE(judge_window(e).known);
    e.vx_second_half = 0.507; // 0.012 apart
    EXPECT_EQ(judge_window(e).unmet, "vx_halves");
}

// A creep the halves miss: the lattice start of (24, 4) (docs/sweeps.md) crept at 0.00184 a
// unit through its 100-window, its halves 0.09 apart (target 0.17), with tau 131: 0.24 still
// to go. The drift test asks for more; without a tau (no saturation fit) it is not made.
TEST(StopRule, AWindowStillCreepingIsNotKnown) {
    WindowEvidence e = evidence_within_targets(); // vx 30: target 0.3
    e.tau = 131;
    e.vx_slope = 0.0005; // 0.066 to go
    EXPECT_TRUE(judge_window(e).known);
    e.vx_slope = -0.0025; // 0.33 to go, downwards
    EXPECT_EQ(judge_window(e).unmet, "vx_drift");
    e.tau = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(judge_window(e).known);
    // The slope of the window's rows only: a line from t = 10 on, a step before it.
    const std::vector<double> t{0, 5, 10, 11, 12, 13}, v{-50, 70, 3.0, 3.5, 4.0, 4.5};
    EXPECT_DOUBLE_EQ(window_drift(t, v, 10), 0.5);
    EXPECT_TRUE(std::isnan(window_drift(t, v, 13))); // one row: no slope
}

TEST(StopRule, AWindowAtRestIsKnownWhateverElseItSays) {
    WindowEvidence e = evidence_within_targets();
    e.wall_weight_ratio.error = NAN;
    e.second_half = "B";
    e.at_rest = true;
    const WindowVerdict v = judge_window(e);
    EXPECT_TRUE(v.known);
    EXPECT_TRUE(v.at_rest);
    StopState state;
    state.averaging = true;
    state.saturated_at = 51;
    state.half = kFirstHalfWindow;
    judge(state, v);
    EXPECT_EQ(state.reason, StopReason::rest);
    EXPECT_TRUE(state.at_rest);
}

TEST(StopRule, AnOscillatingFlowAveragesThreeWholePeriods) {
    Regime whole;
    whole.features.energy_oscillates = true;
    whole.features.energy.period = 80;
    WindowEvidence e = evidence_within_targets();
    e.whole = &whole;
    e.window = 200;
    WindowVerdict v = judge_window(e);
    EXPECT_EQ(v.unmet, "oscillation_periods");
    EXPECT_DOUBLE_EQ(v.least_window, 240);
    e.window = 400;
    EXPECT_TRUE(judge_window(e).known);
    // A coherent lateral swing (com_y's, or the core's own) counts likewise; an incoherent
    // one not, nor one whose return is within two Bartlett standard errors of zero (the
    // slow wander of (44, 4)'s com_y: 0.336 +- 0.223 at a "period" of 168 in a 400-window,
    // 0.384 +- 0.296 at 86 in a 200-window).
    whole.features.energy_oscillates = false;
    for (Oscillation* swing : {&whole.features.lateral, &whole.features.core_swing}) {
        swing->period = 202;
        swing->coherence = 0.85;
        swing->coherence_error = 0.2;
        EXPECT_EQ(judge_window(e).unmet, "oscillation_periods");
        EXPECT_DOUBLE_EQ(judge_window(e).least_window, 606);
        swing->coherence = 0.1;
        EXPECT_TRUE(judge_window(e).known);
        swing->coherence = 0.336;
        swing->coherence_error = 0.223;
        EXPECT_TRUE(judge_window(e).known);
        *swing = Oscillation{};
    }
}

// Halves apart beyond the target and beyond their noise: the first half still held the
// transient (a start near V_L whose structure changed fast, the speed slowly), so the window
// moves on by a half, its second half the next one's first, instead of doubling with the
// transient kept in its mean. Halves as far apart within their noise, or a window shorter
// than its oscillations ask, double as before.
TEST(StopRule, AWindowStillRelaxingMovesOnInsteadOfDoubling) {
    WindowEvidence e = evidence_within_targets(); // vx 30: target 0.3
    e.vx_first_half = 30.5;
    e.vx_second_half = 30.0;
    e.vx_first_half_err = e.vx_second_half_err = 0.05; // 0.5 apart: 7 combined errors
    WindowVerdict v = judge_window(e);
    EXPECT_EQ(v.unmet, "vx_halves");
    EXPECT_TRUE(v.relaxing);
    StopState state;
    state.averaging = true;
    state.saturated_at = state.seen_at = 50;
    state.half = kFirstHalfWindow;
    StopState before = state;
    judge(state, v);
    EXPECT_FALSE(state.done());
    EXPECT_DOUBLE_EQ(state.saturated_at, 100); // the old midpoint
    EXPECT_DOUBLE_EQ(state.seen_at, 50);       // where saturation was seen
    EXPECT_DOUBLE_EQ(state.midpoint(), 150);   // the old end
    EXPECT_DOUBLE_EQ(state.window_end(), 200); // half as long a wait as doubling's
    EXPECT_EQ(describe_change(before, state),
              "window [50, 150] still relaxing (vx_halves; halves C, C): moved on to [100, 200]");
    e.vx_first_half_err = e.vx_second_half_err = 0.2; // 1.8 combined errors: noise
    EXPECT_FALSE(judge_window(e).relaxing);
    e.vx_first_half_err = NAN; // unknown: no trend
    EXPECT_FALSE(judge_window(e).relaxing);
    e.vx_first_half_err = 0.05;
    Regime whole;
    whole.features.energy_oscillates = true;
    whole.features.energy.period = 80; // asks 240 of this 100-window
    e.whole = &whole;
    v = judge_window(e);
    EXPECT_EQ(v.unmet, "vx_halves, oscillation_periods");
    EXPECT_FALSE(v.relaxing);
    before = state;
    judge(state, v);
    EXPECT_DOUBLE_EQ(state.saturated_at, 100);
    EXPECT_DOUBLE_EQ(state.window_end(), 300);
    EXPECT_TRUE(judge_window(evidence_within_targets()).known);
    EXPECT_FALSE(judge_window(evidence_within_targets()).relaxing);
}

TEST(StopRule, TheWindowDoublesUntilKnownAndTheCapEndsIt) {
    const Series s = saturation(30.0, 30.0, 400.0, 0.002);
    StopState state;
    std::size_t row = 0;
    while (row < s.t.size() && !look_for_saturation(state, s.upto(row + 1)))
        row += kSteadyTestEvery;
    ASSERT_TRUE(state.averaging);
    const double t_s = state.saturated_at;
    EXPECT_DOUBLE_EQ(t_s, s.t[row]);
    EXPECT_DOUBLE_EQ(state.window_end(), t_s + 2 * kFirstHalfWindow);
    EXPECT_FALSE(look_for_saturation(state, s.upto(row + 11))); // seen once
    WindowVerdict unknown;
    unknown.unmet = "mu_w";
    judge(state, unknown);
    EXPECT_FALSE(state.done());
    EXPECT_DOUBLE_EQ(state.midpoint(), t_s + 2 * kFirstHalfWindow); // the old window
    EXPECT_DOUBLE_EQ(state.window_end(), t_s + 4 * kFirstHalfWindow);
    judge(state, judge_window(evidence_within_targets()));
    EXPECT_EQ(state.reason, StopReason::saturated);
    EXPECT_EQ(state.first_half, "C");
    StopState capped;
    capped.averaging = true;
    reach_cap(capped);
    EXPECT_EQ(capped.reason, StopReason::cap);
    reach_cap(state); // a decided stop stays
    EXPECT_EQ(state.reason, StopReason::saturated);
}

// The log's lines name what was decided, and why a window doubled.
TEST(StopRule, EachDecisionIsDescribedOnceAndWhyAWindowDoubled) {
    StopState before;
    StopState after = before;
    EXPECT_EQ(describe_change(before, after), "");
    after.averaging = true;
    after.saturated_at = 237;
    after.half = kFirstHalfWindow;
    after.remaining = 0.2921;
    after.tolerance = 0.2946;
    EXPECT_EQ(describe_change(before, after),
              "saturated at t = 237 (transient left 0.292, below 0.295): window [237, 337]");
    before = after;
    WindowVerdict v;
    v.unmet = "vx_halves, oscillation_periods";
    v.least_window = 256.8;
    v.first_half = "C";
    v.second_half = "R";
    judge(after, v);
    EXPECT_EQ(describe_change(before, after),
              "window [237, 337] not known (vx_halves, oscillation_periods; the oscillations ask "
              "a window of 256.8; halves C, R): doubled to [237, 437]");
    before = after;
    judge(after, judge_window(evidence_within_targets()));
    EXPECT_EQ(describe_change(before, after), "window [237, 437] known: stop (saturated)");
    EXPECT_EQ(describe_change(after, after), "");
    StopState never;
    StopState capped = never;
    reach_cap(capped);
    EXPECT_EQ(describe_change(never, capped),
              "the cap reached, not yet known (not saturated): stop");
    StopState resting = never;
    resting.averaging = resting.at_rest = true;
    resting.saturated_at = 60;
    resting.half = 0.5 * kRestAveraging;
    EXPECT_EQ(describe_change(never, resting), "at rest at t = 60: averaging to 110");
}

TEST(StopRecord, RoundTripsEveryFieldAndRefusesABadOne) {
    StopState s;
    s.averaging = true;
    s.reason = StopReason::saturated;
    s.saturated_at = 412.3000000000001;
    s.seen_at = 312.3; // the window moved on once from where saturation was seen
    s.half = 100;
    s.remaining = 0.0123456789012345;
    s.tolerance = 0.15;
    s.unmet = "";
    s.first_half = "C";
    s.second_half = "C";
    s.least_window = 606;
    EXPECT_EQ(io::parse_stop_record(io::stop_record_toml(s), "stop.toml"), s);
    // A record of a build before windows moved on has no saturation_seen_at: the start.
    std::string old = io::stop_record_toml(s);
    old.erase(old.find("saturation_seen_at"),
              old.find("half_window") - old.find("saturation_seen_at"));
    EXPECT_EQ(io::parse_stop_record(old, "stop.toml").seen_at, s.saturated_at);
    StopState fresh; // NaNs and "?" labels
    const StopState back = io::parse_stop_record(io::stop_record_toml(fresh), "stop.toml");
    EXPECT_TRUE(std::isnan(back.saturated_at));
    EXPECT_EQ(back.first_half, "?");
    EXPECT_EQ(back.reason, StopReason::none);
    std::string bad = io::stop_record_toml(s);
    bad.replace(bad.find("\"saturated\""), 11, "\"sideways\"");
    try {
        io::parse_stop_record(bad, "dir/stop.toml");
        FAIL() << "a bad stop reason was read";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("dir/stop.toml: stop = \"sideways\""),
                  std::string::npos)
            << e.what();
    }
}

namespace {
namespace fs = std::filesystem;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

// A bed at rest on a level base (4 x 6 channel, H 1: 46 grains; dt 4e-4, 12 steps a contact:
// the rule's mechanics are tested here, and sanitizer builds run it too) run with
// run.stop_when_known: its energy and velocity steady over the first 50, it saturates there
// (as a flow: its collapse is in that stretch, so it was not yet at rest over it), and its
// first window (100) is at rest throughout: it stops there, at 151 of its 300, as `rest`
// (its vanishing vibration's relative swings would otherwise read as an oscillation that
// asks for ever longer windows: it ran to the cap before the rest test of the window).
std::string rest_bed_cmd(const fs::path& out) {
    const fs::path config = fs::temp_directory_path() / "chuteflow_known_stop.toml";
    std::ofstream(config)
        << "[geometry]\nlength = 4\nwidth = 6\n[flow]\nangle_deg = 0\n"
           "mass_holdup = 1\n[run]\nduration = 300\nstop_when_known = true\n"
           "threads = 1\ndt = 4e-4\n[output]\nfield_bin = 0.5\ncheckpoint_interval = 10\n";
    return std::string(CHUTEFLOW_BINARY) + " run " + config.string() + " --out " + out.string();
}
} // namespace

TEST(KnownStop, ARunStopsAtItsVerdictAndResumesAndAnalyzesToTheSameFiles) {
    const fs::path root = fs::temp_directory_path() / "chuteflow_known_stop";
    fs::remove_all(root);
    const fs::path ref = root / "reference", cut = root / "cut", copy = root / "copy";
    const chuteflow::testing::Result run = shell(rest_bed_cmd(ref));
    ASSERT_EQ(run.status, 0);
    const StopState s = io::parse_stop_record(slurp(ref / "stop.toml"), "stop.toml");
    // Its log says where it saturated and why it stopped.
    EXPECT_NE(run.output.find(fmt::format("chuteflow: saturated at t = {:g}", s.saturated_at)),
              std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("known: stop (rest)"), std::string::npos) << run.output;
    EXPECT_EQ(s.reason, StopReason::rest) << slurp(ref / "stop.toml");
    EXPECT_TRUE(s.at_rest);
    EXPECT_GE(s.saturated_at, kSaturationTrendWindow);
    EXPECT_DOUBLE_EQ(s.window_end() - s.saturated_at, 2 * kFirstHalfWindow);
    const std::string summary = slurp(ref / "summary.json");
    EXPECT_NE(summary.find("\"stop\": \"rest\""), std::string::npos) << summary;
    // The window is the verdict's: from saturation to the end, the run's last row.
    const double end = s.window_end();
    EXPECT_LT(end, 300.0);
    EXPECT_NE(summary.find(fmt::format("\"window_start\": {},", s.saturated_at)), std::string::npos)
        << summary;
    EXPECT_NE(summary.find(fmt::format("\"window_end\": {},", end)), std::string::npos) << summary;

    // Killed (-9) at t = 130, past the midpoint (101) and its checkpoint at 110 or 120 (one
    // every 10: the rule's state and the first half's sums), before the end (151); resumed:
    // the same files.
    shell("(" + rest_bed_cmd(cut) + " & pid=$!; while [ \"$(wc -l < " +
          (cut / "timeseries.csv").string() +
          " 2>/dev/null || echo 0)\" -lt 1302 ]; do sleep 0.002; done; kill -9 $pid; wait $pid)");
    EXPECT_FALSE(fs::exists(cut / "performance.json"));
    ASSERT_EQ(shell(rest_bed_cmd(cut)).status, 0);
    for (const char* f :
         {"timeseries.csv", "fields.csv", "profile.csv", "base_profile.csv", "stop.toml"})
        EXPECT_EQ(slurp(cut / f), slurp(ref / f)) << f;

    // analyze of a copy (without checkpoints) writes the same summary.
    fs::create_directories(copy);
    for (const char* f : {"config.toml", "timeseries.csv", "fields.csv", "profile.csv",
                          "base_profile.csv", "stop.toml"})
        fs::copy_file(ref / f, copy / f);
    ASSERT_EQ(shell(std::string(CHUTEFLOW_BINARY) + " analyze " + copy.string()).status, 0);
    EXPECT_EQ(slurp(copy / "summary.json"), summary);
}

TEST(KnownStop, TheRulesStateAndHalvesRoundTripInACheckpoint) {
    io::RunCheckpoint c;
    c.engine.step = 99;
    c.end_step = 1000;
    io::KnownStopState k;
    k.state.averaging = true;
    k.state.saturated_at = 250.5;
    k.state.seen_at = 200.5;
    k.state.half = 100;
    k.state.remaining = 0.02; // set: NaN fields would never compare equal
    k.state.tolerance = 0.15;
    k.state.unmet = "mu_w, regime_halves";
    k.state.first_half = "R";
    k.state.second_half = "U";
    k.first_half.samples = 7;
    k.first_half.grid.resize(3);
    k.first_half.grid.mass = {1.0, 2.0, 3.5};
    k.second_half.samples = 2;
    c.known_stop = k;
    const io::RunCheckpoint back = io::decode_checkpoint(io::encode_checkpoint(c));
    ASSERT_TRUE(back.known_stop.has_value());
    EXPECT_EQ(back.known_stop->state, k.state);
    EXPECT_EQ(back.known_stop->first_half.samples, 7u);
    EXPECT_EQ(back.known_stop->first_half.grid.mass, k.first_half.grid.mass);
    EXPECT_EQ(back.known_stop->second_half.samples, 2u);
    // From version 12 (before seen_at), saturation was seen where the window starts.
    const io::RunCheckpoint v12 = io::decode_checkpoint(io::encode_checkpoint(c, 12));
    EXPECT_EQ(v12.known_stop->state.seen_at, 250.5);
    // Without the rule, and from version 6 (before it), none.
    c.known_stop.reset();
    EXPECT_FALSE(io::decode_checkpoint(io::encode_checkpoint(c)).known_stop.has_value());
    EXPECT_FALSE(io::decode_checkpoint(io::encode_checkpoint(c, 6)).known_stop.has_value());
}

namespace {
// A number of summary.json, by its key.
double summary_value(const std::string& json, const std::string& key) {
    const std::string k = "\"" + key + "\": ";
    const auto at = json.find(k);
    if (at == std::string::npos) return NAN;
    const std::string rest = json.substr(at + k.size());
    return rest.rfind("null", 0) == 0 ? NAN : std::stod(rest);
}
} // namespace

// The rule replayed on the committed validation runs' own time series (made without it, with
// 500-windows or the 300 of the shorter ones): where each would have saturated and stopped
// (against where run.stop_when_steady would have: its steady_seen_at + 500), and whether its
// window's means agree with the committed window's (summary.json). They agree within the
// rule's targets everywhere, and within 3 combined block-averaging errors for mu_b, mu_w, the
// wall-weight ratio and C_M; vx_mean's short-window error bar is too small for its slow
// wander: it differs by 2.2-3.4 of them (0.3-0.5 %, under the 1 % target; docs/sweeps.md).
// Only the time-series targets are replayed: the halves' regimes need the halves' maps, which
// those runs did not keep. Their series are sampled every 0.5, so the replay tests every
// 5 sqrt(D/g) instead of every 1.
TEST(StopRule, OnTheValidationRunsTheWindowsAgreeWithTheCommittedOnes) {
    std::printf("%-10s %6s %6s %6s %6s | %-26s %-26s %-26s %-26s\n", "point", "t_sat", "t_stop",
                "t_old", "t_end", "vx_mean", "mu_b", "wall_weight_ratio", "com_z");
    for (const char* point :
         {"theta18_H5", "theta26_H4", "theta33_H5", "theta36_H8", "theta42_H8", "theta48_H8"}) {
        const std::string dir = std::string(CHUTEFLOW_SOURCE_DIR) + "/validation/" + point;
        const Columns ts = io::read_csv_columns(dir + "/timeseries.csv");
        const std::string committed = slurp(dir + "/summary.json");
        const std::size_t grains = static_cast<std::size_t>(summary_value(committed, "N"));
        const EnergySeries all{ts.at("t"), ts.at("kinetic_energy"), ts.at("vx_mean"), grains};
        StopState state;
        for (std::size_t k = 0; k < all.t.size() && !state.averaging; k += kSteadyTestEvery)
            look_for_saturation(state, all.first(k + 1));
        ASSERT_TRUE(state.averaging) << point << " never saturates";
        // Windows doubling from the first, judged on the series' own error bars.
        Summary s;
        while (true) {
            SummaryInputs in;
            in.grains = grains;
            in.timeseries = &ts;
            in.window_start = state.saturated_at;
            in.window_stop = state.window_end();
            s = summarize(in);
            WindowEvidence e;
            e.window = s.window_end - s.window_start;
            e.vx_mean = s.vx_mean;
            e.mu_b = s.mu_b;
            e.mu_w = s.mu_w;
            e.wall_weight_ratio = s.wall_weight_ratio;
            e.com_z = s.com_z;
            e.first_half = e.second_half = 'x'; // not replayed
            SummaryInputs first_half = in, second_half = in;
            first_half.window_stop = state.midpoint();
            second_half.window_start = state.midpoint();
            const Summary first = summarize(first_half), second = summarize(second_half);
            e.vx_first_half = first.vx_mean.value;
            e.vx_second_half = second.vx_mean.value;
            e.vx_first_half_err = first.vx_mean.error;
            e.vx_second_half_err = second.vx_mean.error;
            e.vx_slope = window_drift(ts.at("t"), ts.at("vx_mean"), state.saturated_at);
            // tau from the whole committed series' fit (a run fits its series so far).
            e.tau = s.if_saturation_seen(s.fit.tau);
            const WindowVerdict v = judge_window(e);
            if (v.known || state.window_end() >= all.t.back()) break;
            judge(state, v);
        }
        const auto cell = [&](const char* key, const Estimate& mine, double target) {
            const double theirs = summary_value(committed, key);
            const double sigma =
                std::hypot(mine.error, summary_value(committed, std::string(key) + "_err"));
            EXPECT_LE(std::abs(mine.value - theirs), std::max(3.0 * sigma, target))
                << point << " " << key << ": " << mine.value << " +- " << mine.error << " against "
                << theirs;
            return fmt::format("{:.4g} vs {:.4g} ({:+.1f} s)", mine.value, theirs,
                               (mine.value - theirs) / sigma);
        };
        const std::string vx = cell("vx_mean", s.vx_mean, vx_target(s.vx_mean.value)),
                          mu_b = cell("mu_b", s.mu_b, kTargetFriction),
                          wwr = cell("wall_weight_ratio", s.wall_weight_ratio, kTargetWallWeight),
                          com = cell("com_z", s.com_z, kTargetComZRelative * s.com_z.value);
        cell("mu_w", s.mu_w, kTargetFriction);
        const double old_stop =
            std::min(summary_value(committed, "steady_seen_at") + 500.0, 2000.0);
        std::printf("%-10s %6.0f %6.0f %6.0f %6.0f | %-26s %-26s %-26s %-26s\n", point,
                    state.saturated_at, s.window_end, old_stop, all.t.back(), vx.c_str(),
                    mu_b.c_str(), wwr.c_str(), com.c_str());
    }
}
