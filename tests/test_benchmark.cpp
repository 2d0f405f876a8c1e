// `chuteflow bench`'s problems are the ones docs/performance.md and the LAMMPS anchors
// describe: sizes and what a measurement reports.
#include "app/benchmark.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

using namespace chuteflow::app;

TEST(Benchmark, DeepBedIsTheAnchorsFiftyTwoThousandGrains) {
    // A thousandth of the durations: 6 steps of collapse, 10 timed, on 1 and 2 threads.
    BenchOptions o;
    o.name = "deep";
    o.time_scale = 1e-3;
    std::ostringstream out;
    const std::vector<BenchResult> r = run_benchmark(o, out);
    ASSERT_EQ(r.size(), 2u);
    for (const BenchResult& m : r) {
        EXPECT_EQ(m.name, "deep");
        EXPECT_EQ(m.grains, 51948u); // H = 20 in the 20 x 68 channel (issue 17, the anchors)
        EXPECT_EQ(m.steps, 10u);     // 1e-3 of 1 time unit at dt = 1e-4
        EXPECT_GT(m.grain_steps_per_s(), 0.0);
    }
    EXPECT_EQ(r[0].threads, 1);
    EXPECT_EQ(r[1].threads, 2);
    EXPECT_NE(out.str().find("deep      bed"), std::string::npos) << out.str();
}

TEST(Benchmark, UnknownNameIsRefusedWithTheNames) {
    BenchOptions o;
    o.name = "shallow";
    std::ostringstream out;
    try {
        run_benchmark(o, out);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("protocol, dense, deep or scaling"), std::string::npos)
            << e.what();
    }
}
