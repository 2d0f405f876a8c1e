// Configuration parsing: defaults, overrides, and every refusal names its key.
#include "app/prepared_run.hpp"
#include "core/hertz_mindlin.hpp"
#include "io/config.hpp"
#include "io/whole_file.hpp"
#include "setup/random_packing.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace chuteflow;

namespace {
io::Config parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return io::parse_config(text, "test.toml", "/tmp", overrides);
}

// The error message of a refused configuration (empty if it was accepted).
std::string refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        app::prepare_run(parse(text, overrides));
    } catch (const io::ConfigError& e) {
        return e.what();
    }
    return {};
}
} // namespace

TEST(Config, EmptyFileGivesThePapersDefaults) {
    const io::Config c = parse("");
    EXPECT_EQ(c.geometry.length, 20.0);
    EXPECT_EQ(c.geometry.width, 68.0);
    EXPECT_FALSE(c.geometry.periodic_y);
    EXPECT_EQ(c.contact.restitution, 0.972);
    EXPECT_EQ(c.contact.friction, 0.33);
    EXPECT_EQ(c.wall.restitution, 0.8);
    EXPECT_EQ(c.wall.friction, 0.596);
    EXPECT_EQ(c.contact.law, "linear");
    EXPECT_EQ(c.contact.stiffness, 2e5);
    EXPECT_NEAR(c.contact.tangential_stiffness_ratio.value_or(0), 2.0 / 7.0, 1e-15);
    EXPECT_FALSE(c.contact.youngs_modulus.has_value());
}

TEST(Config, ABumpyBaseTakesTheGrainsDiameterUnlessGivenOne) {
    EXPECT_EQ(parse("").base.kind, "flat");
    EXPECT_FALSE(parse("").base.grain_diameter.has_value());
    EXPECT_EQ(parse("[base]\nkind = \"bumpy\"\n[grains]\ndiameter = 1.5\n").base.grain_diameter,
              1.5);
    EXPECT_EQ(parse("[base]\nkind = \"bumpy\"\ngrain_diameter = 0.5\n").base.grain_diameter, 0.5);
    for (const auto& [text, what] : std::vector<std::pair<std::string, std::string>>{
             {"[base]\ngrain_diameter = 0.5\n", "base.grain_diameter: only with base.kind"},
             {"[base]\nkind = \"rough\"\n", "base.kind: must be \"flat\" or \"bumpy\""},
             {"[base]\nkind = \"bumpy\"\ngrain_diameter = -1\n",
              "base.grain_diameter: must be positive"}}) {
        try {
            parse(text);
            ADD_FAILURE() << text << " was accepted";
        } catch (const io::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    }
}

// Grains of an init file that start inside a bumpy base's glued grains are refused, naming
// the file and the grain; above them they are accepted.
TEST(Config, InitFileGrainsInsideTheBumpyBaseAreRefused) {
    const std::string file =
        (std::filesystem::temp_directory_path() / "chuteflow_test_bumpy_init.csv").string();
    const std::string base = "[geometry]\nlength = 10\nwidth = 10\n[base]\nkind = \"bumpy\"\n"
                             "[init]\nfile = \"" +
                             file + "\"\n";
    std::ofstream(file) << "x,y,z,vx,vy,vz\n5,5,0.6,0,0,0\n";
    const std::string low = refusal(base);
    EXPECT_NE(low.find("init.file: " + file + ": grain 0 (row 1) overlaps the bumpy base"),
              std::string::npos)
        << low;
    std::ofstream(file) << "x,y,z,vx,vy,vz\n5,5,2.2,0,0,0\n";
    EXPECT_EQ(refusal(base), "");
}

// init.velocity_scale: the file's grains in the same places, every velocity and spin
// multiplied (a chained sweep point's start at its predicted speed); without a file, refused.
TEST(Config, InitVelocityScaleMultipliesTheFilesMotion) {
    const std::string file =
        (std::filesystem::temp_directory_path() / "chuteflow_test_scaled_init.csv").string();
    std::ofstream(file) << "x,y,z,vx,vy,vz,wx,wy,wz\n5,5,2,3,-1,0.5,0.2,-4,1\n"
                           "2,7,3.5,-2,0.25,1,0,0.5,-1\n";
    const std::string base =
        "[geometry]\nlength = 10\nwidth = 10\n[init]\nfile = \"" + file + "\"\n";
    const app::PreparedRun one = app::prepare_run(parse(base));
    const app::PreparedRun scaled = app::prepare_run(parse(base + "velocity_scale = 1.5\n"));
    EXPECT_EQ(scaled.particles.x, one.particles.x);
    EXPECT_EQ(scaled.particles.z, one.particles.z);
    ASSERT_EQ(scaled.particles.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(scaled.particles.vx[i], 1.5 * one.particles.vx[i]);
        EXPECT_EQ(scaled.particles.vy[i], 1.5 * one.particles.vy[i]);
        EXPECT_EQ(scaled.particles.vz[i], 1.5 * one.particles.vz[i]);
        EXPECT_EQ(scaled.particles.wx[i], 1.5 * one.particles.wx[i]);
        EXPECT_EQ(scaled.particles.wy[i], 1.5 * one.particles.wy[i]);
        EXPECT_EQ(scaled.particles.wz[i], 1.5 * one.particles.wz[i]);
    }
    EXPECT_EQ(one.particles.vx[0], 3.0);
    EXPECT_EQ(refusal("[init]\nvelocity_scale = 2\n"),
              "init.velocity_scale: scales the grains of an init.file; set init.file or "
              "remove it");
    EXPECT_EQ(refusal(base + "velocity_scale = 0\n"),
              "init.velocity_scale: must be positive, got 0");
}

TEST(Config, EachContactLawTakesItsOwnKeysAndRefusesTheOthers) {
    const io::Config h = parse("[contact]\nlaw = \"hertz\"\n");
    EXPECT_EQ(h.contact.youngs_modulus, 1e7);
    EXPECT_EQ(h.contact.poisson_ratio, 0.3);
    EXPECT_FALSE(h.contact.stiffness.has_value());
    EXPECT_FALSE(h.contact.tangential_stiffness_ratio.has_value());
    // The resolved file reads back the same, and names no key of the other law.
    const std::string toml = io::to_toml(h);
    EXPECT_EQ(toml.find("stiffness ="), std::string::npos) << toml;
    EXPECT_EQ(io::to_toml(parse(toml)), toml);
    const auto refused = [](const std::string& text, const std::string& what) {
        try {
            parse(text);
            ADD_FAILURE() << text << " was accepted";
        } catch (const io::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    refused("[contact]\nlaw = \"hertz\"\nstiffness = 1e5\n",
            "contact.stiffness: not a key of contact.law = \"hertz\"");
    refused("[contact]\nlaw = \"hertz\"\ntangential_stiffness_ratio = 0.5\n",
            "contact.tangential_stiffness_ratio: not a key");
    refused("[contact]\nyoungs_modulus = 1e6\n",
            "contact.youngs_modulus: not a key of contact.law = \"linear\"");
    refused("[contact]\nlaw = \"hertz\"\npoisson_ratio = 0.5\n",
            "contact.poisson_ratio: must be in [0, 0.5)");
    refused("[contact]\nlaw = \"hooke\"\n", "contact.law: must be \"linear\" or \"hertz\"");
    refused("[contact]\nrestitution_speed = 1\n",
            "contact.restitution_speed: not a key of contact.law = \"linear\"");
    refused("[contact]\nlaw = \"hertz\"\nrestitution_speed = 0\n",
            "contact.restitution_speed: must be positive");
}

// contact.restitution_speed sets each material's viscoelastic time from its own pair (two
// grains; a grain on a plane), so that each rebounds with its own e at that speed; without
// it the Hertz law damps as Tsuji's (no viscoelastic time).
TEST(Config, RestitutionSpeedSetsEachMaterialsViscoelasticTime) {
    const std::string hertz = "[flow]\nparticles = 10\n[contact]\nlaw = \"hertz\"\n";
    const app::PreparedRun tsuji = app::prepare_run(parse(hertz));
    EXPECT_EQ(tsuji.params.grain_contact.viscoelastic_time, 0.0);
    EXPECT_EQ(tsuji.params.boundary_contact.viscoelastic_time, 0.0);
    const app::PreparedRun r = app::prepare_run(parse(hertz + "restitution_speed = 2\n"));
    const double e_star = core::HertzMindlin::effective_modulus(1e7, 0.3);
    EXPECT_DOUBLE_EQ(r.params.grain_contact.viscoelastic_time,
                     core::HertzMindlin::viscoelastic_time(0.972, 2.0, e_star, 0.25, 0.5));
    EXPECT_DOUBLE_EQ(r.params.boundary_contact.viscoelastic_time,
                     core::HertzMindlin::viscoelastic_time(0.8, 2.0, e_star, 0.5, 1.0));
    EXPECT_NE(io::to_toml(r.config).find("restitution_speed = 2"), std::string::npos);
}

TEST(Config, ReadsEverySectionAndAcceptsIntegersForNumbers) {
    const io::Config c = parse(R"(
[geometry]
length = 30
width = 40.5
periodic_y = true
[flow]
angle_deg = 35
particles = 1000
[run]
duration = 12.5
seed = 42
threads = 2
)");
    EXPECT_EQ(c.geometry.length, 30.0);
    EXPECT_EQ(c.geometry.width, 40.5);
    EXPECT_TRUE(c.geometry.periodic_y);
    EXPECT_EQ(c.flow.angle_deg, 35.0);
    EXPECT_EQ(*c.flow.particles, 1000);
    EXPECT_FALSE(c.flow.mass_holdup.has_value());
    EXPECT_EQ(c.run.seed, 42);
}

TEST(Config, SetOverridesTheFile) {
    const io::Config c = parse("[flow]\nangle_deg = 30\n", {"flow.angle_deg=40", "run.duration = 3",
                                                            "geometry.periodic_y=true"});
    EXPECT_EQ(c.flow.angle_deg, 40.0);
    EXPECT_EQ(c.run.duration, 3.0);
    EXPECT_TRUE(c.geometry.periodic_y);
}

TEST(Config, RefusesUnknownKeysWrongTypesAndImpossibleValues) {
    EXPECT_EQ(refusal("[geometry]\nlenght = 20\n"), "geometry.lenght: unknown key");
    EXPECT_EQ(refusal("[geometri]\nlength = 20\n"), "geometri.length: unknown key");
    EXPECT_EQ(refusal("[geometry]\nlength = \"long\"\n"),
              "geometry.length: expected a number, got a string");
    EXPECT_EQ(refusal("[geometry]\nwidth = -3\n"), "geometry.width: must be positive, got -3");
    // Found by the fuzzer: a channel this long overflowed the lattice's site count.
    EXPECT_EQ(refusal("[geometry]\nlength = 55555555555559\n"),
              "geometry.length: must be at most 1e+07 D (this version's limit), got "
              "55555555555559");
    EXPECT_EQ(refusal("[contact]\nrestitution = 1.2\n"),
              "contact.restitution: must be in (0, 1], got 1.2");
    EXPECT_EQ(refusal("[wall]\nrestitution = 0\n"), "wall.restitution: must be in (0, 1], got 0");
    EXPECT_EQ(refusal("[wall]\nrolling_friction = -0.1\n"),
              "wall.rolling_friction: must be zero or positive, got -0.1");
    EXPECT_EQ(refusal("[flow]\nparticles = 10.5\n"),
              "flow.particles: expected an integer, got a number");
    EXPECT_EQ(refusal("[flow]\nangle_deg = 95\n"), "flow.angle_deg: must be in [0, 90), got 95");
    EXPECT_EQ(refusal("[geometry]\nperiodic_y = 1\n"),
              "geometry.periodic_y: expected true or false, got an integer");
    EXPECT_EQ(refusal("geometry = 3\n"), "geometry: expected a [geometry] section");
    EXPECT_EQ(refusal("[flow]\nmass_holdup = 4\nparticles = 100\n"),
              "flow.mass_holdup and flow.particles: give one of them, not both");
    EXPECT_EQ(refusal("", {"flowangle=3"}), "--set flowangle=3: expected section.key=value");
    EXPECT_EQ(refusal("", {"run.bogus=3"}), "run.bogus: unknown key");
}

TEST(Config, InitPackingChoosesTheStartAndNamesAWrongChoice) {
    const std::string small = "[geometry]\nlength = 10\nwidth = 10\n[flow]\nparticles = 200\n";
    const app::PreparedRun r = app::prepare_run(parse(small + "[init]\npacking = \"random\"\n"));
    const core::Particles expected =
        setup::random_packing({{10.0, 10.0, false}, 200, 1.0, 0.0, 0.1, 1});
    EXPECT_EQ(r.particles.z, expected.z);
    EXPECT_EQ(refusal(small + "[init]\npacking = \"hexagonal\"\n"),
              "init.packing: must be \"lattice\" or \"random\", got \"hexagonal\"");
    EXPECT_EQ(refusal("[init]\nfile = \"/tmp/x.csv\"\npacking = \"random\"\n"),
              "init.packing: the grains come from init.file; remove init.packing");
}

TEST(Config, OneStoppingRuleAtATime) {
    EXPECT_EQ(refusal("[run]\nstop_when_steady = true\nstop_when_known = true\n"),
              "run.stop_when_known: one stopping rule at a time; remove run.stop_when_steady");
    EXPECT_EQ(refusal("[run]\nstop_when_known = 1\n").substr(0, 21), "run.stop_when_known: ");
}

TEST(Config, RefusesGrainsThatDoNotFit) {
    EXPECT_NE(refusal("[geometry]\nwidth = 0.9\n").find("geometry.width"), std::string::npos);
    EXPECT_NE(refusal("[geometry]\nlength = 1.5\n").find("geometry.length"), std::string::npos);
    EXPECT_NE(refusal("[grains]\ndiameter = 30\n[geometry]\nwidth=20\nlength=100\n")
                  .find("geometry.width"),
              std::string::npos);
}

TEST(Config, BrokenTomlNamesTheLine) {
    const std::string msg = refusal("[geometry]\nlength = 20\nwidth = = 3\n");
    EXPECT_EQ(msg.rfind("test.toml:3:", 0), 0u) << msg;
}

TEST(Config, TimeStepThatCannotResolveAContactIsRefused) {
    const std::string msg = refusal("[run]\ndt = 0.001\n");
    EXPECT_EQ(msg.rfind("run.dt: 0.001 cannot resolve a binary contact", 0), 0u) << msg;
    EXPECT_TRUE(refusal("[run]\ndt = 0.0001\n").empty());
}

TEST(Config, AutomaticTimeStepIsAFiftiethOfTheContactAndDividesTheSampleInterval) {
    const app::PreparedRun r = app::prepare_run(parse("[flow]\nparticles = 10\n"));
    EXPECT_LE(r.params.dt, r.contact_time / 50.0);
    EXPECT_GT(r.params.dt, r.contact_time / 50.0 * 0.999);
    EXPECT_NEAR(r.sample_every * r.params.dt, 0.1, 1e-15);
}

// run.steps_per_contact: a coarser automatic step (docs/validation.md's dt check), still
// dividing the sample interval; below kMinStepsPerContact it is refused.
TEST(Config, StepsPerContactSetsTheAutomaticTimeStep) {
    const app::PreparedRun r =
        app::prepare_run(parse("[flow]\nparticles = 10\n[run]\nsteps_per_contact = 25\n"));
    EXPECT_LE(r.params.dt, r.contact_time / 25.0);
    EXPECT_GT(r.params.dt, 0.1 / (0.1 * 25.0 / r.contact_time + 1.0)); // one step more a sample
    EXPECT_NEAR(r.sample_every * r.params.dt, 0.1, 1e-15);
    EXPECT_EQ(r.sample_every, 504u); // 0.1 over the paper's contact (0.004967) / 25
    EXPECT_EQ(refusal("[run]\nsteps_per_contact = 5\n"),
              "run.steps_per_contact: must be at least 10 steps, got 5");
}

TEST(Config, HoldupGivesThePapersGrainCount) {
    const app::PreparedRun r = app::prepare_run(parse("[flow]\nmass_holdup = 5\n"));
    EXPECT_EQ(r.particles.size(), 12987u); // round(5 * 6 * 20 * 68 / pi)
    EXPECT_NEAR(r.mass_holdup, 5.0, 2e-4);
}

TEST(Config, ResolvedConfigReadsBackToTheSameRun) {
    const app::PreparedRun r = app::prepare_run(
        parse("[flow]\nangle_deg = 31.5\nmass_holdup = 2\n[grains]\npolydispersity = 0.1\n"));
    const std::string text = io::to_toml(r.config, r.derived_comment);
    const io::Config back = parse(text);
    EXPECT_EQ(io::to_toml(back, r.derived_comment), text);
    EXPECT_EQ(back.run.dt, r.params.dt);
    EXPECT_EQ(*back.flow.mass_holdup, 2.0);
    EXPECT_NE(text.find("# particles = "), std::string::npos);
}

// Every file the project reads whole goes through io::read_whole_file: bytes as they are (a
// NUL, a carriage return), an empty file as empty, and no content for what cannot be read.
TEST(WholeFile, ReadsEveryByteAndNothingFromWhatCannotBeRead) {
    const auto dir = std::filesystem::temp_directory_path() / "chuteflow_test_whole_file";
    std::filesystem::create_directories(dir);
    const std::string bytes("a\0b\r\nc", 6);
    std::ofstream((dir / "bytes").string(), std::ios::binary) << bytes;
    std::ofstream((dir / "empty").string());
    EXPECT_EQ(io::read_whole_file((dir / "bytes").string()), bytes);
    EXPECT_EQ(io::read_whole_file((dir / "empty").string()), "");
    EXPECT_EQ(io::read_whole_file((dir / "missing").string()), std::nullopt);
    EXPECT_EQ(io::read_whole_file(dir.string()), std::nullopt);
    EXPECT_EQ(io::read_required_file((dir / "bytes").string()), bytes);
    EXPECT_THROW(io::read_required_file((dir / "missing").string()), std::runtime_error);
    std::filesystem::remove_all(dir);
}
