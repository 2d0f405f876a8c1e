// The automatic skin's rule (core/skin_choice.hpp): lists that last kTargetSteps, never
// below 0.1 D, moving at most kMaxChange a rebuild.
#include "core/skin_choice.hpp"

#include <gtest/gtest.h>

#include <cmath>

using chuteflow::core::kMaxChange;
using chuteflow::core::kTargetSteps;
using chuteflow::core::next_skin;
using chuteflow::core::SkinBounds;

TEST(SkinChoice, AListThatLastsTheTargetKeepsItsSkin) {
    EXPECT_DOUBLE_EQ(next_skin(0.3, static_cast<std::uint64_t>(kTargetSteps)), 0.3);
}

TEST(SkinChoice, RepeatedChoicesMakeListsLastTheTarget) {
    // Grains whose fastest moves `speed` D a step relative to the mean flow wear a list of
    // skin s out in s / (2 speed) steps: the skin settles at 2 speed kTargetSteps.
    for (const double speed : {2e-3, 4e-3}) {
        double s = SkinBounds::kInitial;
        for (int rebuild = 0; rebuild < 30; ++rebuild)
            s = next_skin(s, static_cast<std::uint64_t>(std::ceil(s / (2.0 * speed))));
        EXPECT_NEAR(s, 2.0 * speed * kTargetSteps, 0.03 * s) << speed;
    }
}

TEST(SkinChoice, StepsAreBoundedAndTheRangeKept) {
    // A list that lasted 1 step asks for far more skin: it gets kMaxChange more.
    EXPECT_DOUBLE_EQ(next_skin(0.2, 1), 0.2 * kMaxChange);
    // A list that lasted long: kMaxChange less, but never below kMin.
    EXPECT_DOUBLE_EQ(next_skin(0.4, 1000000), 0.4 / kMaxChange);
    EXPECT_DOUBLE_EQ(next_skin(0.11, 1000000), SkinBounds::kMin);
    EXPECT_DOUBLE_EQ(next_skin(SkinBounds::kMax, 1), SkinBounds::kMax);
    // A short channel's bound.
    SkinBounds short_channel;
    short_channel.max = 0.15;
    EXPECT_DOUBLE_EQ(next_skin(0.14, 1, short_channel), 0.15);
    // A list rebuilt at once (no step to judge by) keeps its skin.
    EXPECT_DOUBLE_EQ(next_skin(0.3, 0), 0.3);
}
