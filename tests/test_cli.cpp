// The command line: exit codes and one-line errors.
#include "process.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {
using chuteflow::testing::Result;

Result run(const std::string& args) {
    return chuteflow::testing::shell(std::string(CHUTEFLOW_BINARY) + " " + args);
}

std::string write_config(const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() / "chuteflow_cli_test.toml";
    std::ofstream(path) << text;
    return path.string();
}
} // namespace

TEST(Cli, HelpExitsZero) {
    EXPECT_EQ(run("--help").status, 0);
    EXPECT_EQ(run("run --help").status, 0);
}

TEST(Cli, BadKeyGivesOneLineNamingItAndNonZeroExit) {
    const auto out_dir = std::filesystem::temp_directory_path() / "chuteflow_cli_bad";
    std::filesystem::remove_all(out_dir);
    const Result r =
        run("run " + write_config("[flow]\nangle = 30\n") + " --out " + out_dir.string());
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.output, "chuteflow: error: flow.angle: unknown key\n");
    EXPECT_FALSE(std::filesystem::exists(out_dir)); // nothing written
}

TEST(Cli, MissingConfigFileIsNamed) {
    const Result r = run("run /nonexistent/run.toml");
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.output, "chuteflow: error: /nonexistent/run.toml: cannot be opened\n");
}

TEST(Cli, ADirectoryGivenAsTheConfigurationIsRefused) {
    // Read as an empty configuration it would start the all-defaults point (hours).
    const auto dir = std::filesystem::temp_directory_path() / "chuteflow_cli_dir_config";
    std::filesystem::create_directories(dir);
    const Result r = run("run " + dir.string() + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.output,
              "chuteflow: error: " + dir.string() + ": is a directory, not a configuration file\n");
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    const Result s = run("sweep " + dir.string() + " --out " + (dir / "out").string());
    EXPECT_EQ(s.status, 2);
    EXPECT_NE(s.output.find("is a directory"), std::string::npos) << s.output;
}

TEST(Cli, ShippedExamplesAreValid) {
    for (const char* example : {"default.toml", "supported_flow.toml"}) {
        // --set run.duration makes the check quick; the file itself is what is validated.
        const auto out_dir = std::filesystem::temp_directory_path() / "chuteflow_cli_example";
        std::filesystem::remove_all(out_dir);
        const Result r = run("run " + std::string(CHUTEFLOW_SOURCE_DIR) + "/examples/" + example +
                             " --set run.duration=0.01 --out " + out_dir.string());
        EXPECT_EQ(r.status, 0) << r.output;
    }
}
