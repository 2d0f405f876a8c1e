// Whole runs through the application layer: what timeseries.csv says must balance.
#include "app/prepared_run.hpp"
#include "app/progress.hpp"
#include "app/run_simulation.hpp"
#include "io/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace chuteflow;
namespace fs = std::filesystem;

namespace {
struct Table {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    double at(std::size_t row, const std::string& col) const {
        const auto it = std::find(columns.begin(), columns.end(), col);
        return rows.at(row).at(static_cast<std::size_t>(it - columns.begin()));
    }
};

Table read_csv(const fs::path& path) {
    Table t;
    std::ifstream in(path);
    std::string line, cell;
    std::getline(in, line);
    std::istringstream h(line);
    while (std::getline(h, cell, ',')) t.columns.push_back(cell);
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::vector<double> row;
        while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
        t.rows.push_back(row);
    }
    return t;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

double read_number(const fs::path& json, const std::string& key) {
    std::ifstream in(json);
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    const auto at = text.find("\"" + key + "\":");
    return std::stod(text.substr(at + key.size() + 3));
}

fs::path run_small(const std::string& name, const std::vector<std::string>& overrides) {
    const fs::path dir = fs::temp_directory_path() / ("chuteflow_test_" + name);
    fs::remove_all(dir);
    std::vector<std::string> all = {"geometry.length=8",  "geometry.width=10", "flow.angle_deg=35",
                                    "flow.mass_holdup=3", "run.duration=1.5",  "run.threads=2"};
    all.insert(all.end(), overrides.begin(), overrides.end());
    const app::PreparedRun run = app::prepare_run(io::parse_config("", "test", "/tmp", all));
    app::run_simulation(run, {dir.string(), false, nullptr, false});
    return dir;
}
} // namespace

TEST(Run, WritesTheDesignedFilesAndColumns) {
    const fs::path dir = run_small("files", {});
    EXPECT_TRUE(fs::exists(dir / "config.toml"));
    EXPECT_TRUE(fs::exists(dir / "summary.json"));
    const Table t = read_csv(dir / "timeseries.csv");
    for (const char* c : {"t", "vx_mean", "kinetic_energy", "com_z", "median_z", "base_fx",
                          "base_fy", "base_fz", "walls_fx", "walls_fy", "walls_fz"})
        EXPECT_NE(std::find(t.columns.begin(), t.columns.end(), c), t.columns.end()) << c;
    EXPECT_EQ(t.rows.size(), 16u); // t = 0, 0.1, ..., 1.5
    EXPECT_NEAR(t.at(15, "t"), 1.5, 1e-12);
}

// N dvx_mean = sum dt (N sin theta - base_fx - walls_fx), interval by interval, to rounding;
// for each contact law.
void expect_streamwise_momentum_balance(const fs::path& dir) {
    const Table t = read_csv(dir / "timeseries.csv");
    const double n = read_number(dir / "summary.json", "N");
    EXPECT_EQ(n, 458); // round(3 * 6 * 8 * 10 / pi)
    const double sin_t = std::sin(35.0 * M_PI / 180.0);
    double worst = 0;
    for (std::size_t k = 1; k < t.rows.size(); ++k) {
        const double dt = t.at(k, "t") - t.at(k - 1, "t");
        const double lhs = n * (t.at(k, "vx_mean") - t.at(k - 1, "vx_mean"));
        const double rhs = dt * (n * sin_t - t.at(k, "base_fx") - t.at(k, "walls_fx"));
        worst = std::max(worst, std::abs(lhs - rhs) / (dt * n * sin_t));
    }
    EXPECT_LT(worst, 1e-9);
    // Friction on base and walls opposes the flow; the base carries the weight.
    const std::size_t last = t.rows.size() - 1;
    EXPECT_GT(t.at(last, "base_fx"), 0.0);
    EXPECT_LT(t.at(last, "base_fz"), 0.0);
    EXPECT_GT(t.at(last, "vx_mean"), t.at(1, "vx_mean"));
}

TEST(Run, StreamwiseMomentumBalancesExactlyInTheTimeSeries) {
    expect_streamwise_momentum_balance(run_small("momentum", {}));
}

// On a bumpy base the base force is the force on the glued grains (and on the plane beneath
// them): the balance holds with it.
TEST(Run, BumpyBaseRunBalancesMomentumWithTheForceOnTheGluedGrains) {
    const fs::path dir = run_small("bumpy", {"base.kind=\"bumpy\""});
    expect_streamwise_momentum_balance(dir);
    EXPECT_NE(read_text(dir / "config.toml").find("grain_diameter = 1"), std::string::npos);
}

// The same through the Hertz-Mindlin law, whose time step comes from the Hertz contact time
// at 20 sqrt(gD) (E = 1e7, nu = 0.3: t_c = 0.0031728, dt = t_c / 50 rounded down to divide the
// sample interval).
TEST(Run, HertzRunBalancesMomentumWithItsOwnTimeStep) {
    const fs::path dir = run_small("hertz", {"contact.law=\"hertz\""});
    expect_streamwise_momentum_balance(dir);
    const double dt = read_number(dir / "performance.json", "dt");
    EXPECT_NEAR(dt, 0.1 / std::ceil(0.1 * 50 / 0.0031728), 1e-9);
}

TEST(Run, RepeatedRunGivesTheSameTimeSeriesByteForByte) {
    auto slurp = [](const fs::path& p) {
        std::ifstream in(p);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    const fs::path a = run_small("repeat_a", {"run.duration=0.5"});
    const fs::path b = run_small("repeat_b", {"run.duration=0.5"});
    EXPECT_EQ(slurp(a / "timeseries.csv"), slurp(b / "timeseries.csv"));
}

TEST(Run, RefusesToOverwriteAnExistingRun) {
    const fs::path dir = run_small("overwrite", {"run.duration=0.1"});
    const app::PreparedRun run = app::prepare_run(io::parse_config(
        "", "test", "/tmp", {"geometry.length=8", "run.duration=0.1", "flow.particles=10"}));
    EXPECT_THROW(app::run_simulation(run, {dir.string(), false, nullptr, false}), io::ConfigError);
    EXPECT_TRUE(fs::exists(dir / "timeseries.csv"));
}

// The progress line's pieces: the bar fills by whole cells and stays inside its width.
TEST(Progress, BarAndDurations) {
    EXPECT_EQ(app::progress_bar(0.3, 10), "[###-------]");
    EXPECT_EQ(app::progress_bar(-0.5, 4), "[----]");
    EXPECT_EQ(app::progress_bar(2.0, 4), "[####]");
    EXPECT_EQ(app::duration_text(42.2), "42s");
    EXPECT_EQ(app::duration_text(185.0), "3m05s");
    EXPECT_EQ(app::duration_text(4800.0), "1h20m");
}
