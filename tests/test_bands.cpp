// The committed phase-diagram bands (validation/bands): `chuteflow analyze` on a copy of each
// point (its small files, no checkpoint, no initial state) writes its summary.json byte for
// byte, and each point stopped by the rule says why.
#include "process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using chuteflow::testing::Result;
using chuteflow::testing::shell;
using chuteflow::testing::slurp;

TEST(Bands, EachCommittedPointAnalyzesToItsSummary) {
    const fs::path bands = fs::path(CHUTEFLOW_SOURCE_DIR) / "validation" / "bands";
    if (!fs::exists(bands)) GTEST_SKIP() << "no committed bands";
    const fs::path root = fs::temp_directory_path() / "chuteflow_bands_copies";
    fs::remove_all(root);
    int points = 0;
    for (const auto& holdup : fs::directory_iterator(bands)) {
        if (!holdup.is_directory()) continue;
        for (const auto& point : fs::directory_iterator(holdup.path())) {
            const fs::path copy = root / holdup.path().filename() / point.path().filename();
            fs::create_directories(copy.parent_path());
            fs::copy(point.path(), copy, fs::copy_options::recursive);
            const Result r = shell(std::string(CHUTEFLOW_BINARY) + " analyze " + copy.string());
            ASSERT_EQ(r.status, 0) << point.path() << ": " << r.output;
            const std::string summary = slurp(point.path() / "summary.json");
            EXPECT_EQ(slurp(copy / "summary.json"), summary) << point.path();
            EXPECT_NE(summary.find("\"stop\": \""), std::string::npos) << point.path();
            ++points;
        }
    }
    EXPECT_GE(points, 1);
}
