// Adaptive refinement (sweep/refinement.hpp) on a synthetic regime map of the paper's grid.
#include "sweep/refinement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace chuteflow::sweep;

namespace {

// A map shaped like the paper's Fig. 5 (its bands at least 8 deg wide along theta, as the
// coarse grid needs): U below a boundary rising with H, then rolls (R, superposed S at large
// H), supported flows above 30 deg (C, asymmetric A at large H and angle), gas at small H and
// large angle.
std::string regime(double angle, double holdup) {
    if (angle < 14.0 + 0.4 * holdup) return "U";
    if (angle < 30.0) return holdup >= 12 ? "S" : "R";
    if (holdup < 3 && angle >= 44) return "G";
    if (holdup >= 10 && angle >= 38) return "A";
    return "C";
}

const std::vector<double> kHoldups = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 16, 18, 20};

// Coarse grid (every 8 deg from 0 to 48, 5 of the holdups), then refinement rounds, each
// labelling what the last one added, until it adds nothing.
std::vector<LabelledPoint> refined(int* rounds) {
    std::vector<LabelledPoint> points;
    for (double a = 0; a <= 48; a += 8)
        for (double h : {1.0, 4.0, 8.0, 14.0, 20.0}) points.push_back({a, h, regime(a, h)});
    const RefinementTarget target{2.0, 0.0, kHoldups};
    *rounds = 0;
    for (auto added = refinement(points, target); !added.empty();
         added = refinement(points, target)) {
        ++*rounds;
        for (const auto& [a, h] : added) points.push_back({a, h, regime(a, h)});
    }
    return points;
}

const LabelledPoint* find(const std::vector<LabelledPoint>& points, double a, double h) {
    for (const auto& p : points)
        if (p.angle_deg == a && p.mass_holdup == h) return &p;
    return nullptr;
}

} // namespace

TEST(Refinement, FindsTheBoundariesToTwoDegreesWithUnderFortyPercentOfTheGrid) {
    int rounds = 0;
    const std::vector<LabelledPoint> points = refined(&rounds);
    // The full grid at 2 deg over 0-48 and the 15 holdups: 25 x 15 = 375 points.
    const std::size_t full = 25 * kHoldups.size();
    EXPECT_LE(points.size(), static_cast<std::size_t>(0.4 * static_cast<double>(full)))
        << points.size() << " points in " << rounds << " rounds";
    EXPECT_GE(rounds, 2); // 8 -> 4 -> 2 deg
    std::printf("refined: %zu points of %zu in %d rounds\n", points.size(), full, rounds);
    // Every coarse holdup row brackets each change of regime along theta between two sampled
    // angles 2 deg apart: the change is found to the resolution, where it truly is.
    for (double h : {1.0, 4.0, 8.0, 14.0, 20.0})
        for (double a = 0; a + 2 <= 48; a += 2)
            if (regime(a, h) != regime(a + 2, h)) {
                EXPECT_TRUE(find(points, a, h) && find(points, a + 2, h))
                    << "the change between " << a << " and " << a + 2 << " deg at H " << h;
            }
    // No two neighbours (along theta in a row, along H in a column) that differ are further
    // apart than the resolution allows.
    for (const auto& p : points)
        for (const auto& q : points) {
            if (p.label == q.label) continue;
            if (p.mass_holdup == q.mass_holdup && q.angle_deg > p.angle_deg + 2) {
                bool between = false;
                for (const auto& r : points)
                    between = between || (r.mass_holdup == p.mass_holdup &&
                                          r.angle_deg > p.angle_deg && r.angle_deg < q.angle_deg);
                EXPECT_TRUE(between)
                    << p.angle_deg << " and " << q.angle_deg << " at H " << p.mass_holdup;
            }
        }
}

TEST(Refinement, WaitsForLabelsAndAddsNothingWithinTheResolution) {
    const RefinementTarget target{2.0, 20.0, {4, 6, 8}};
    // Unknown labels: nothing to bisect yet.
    EXPECT_TRUE(refinement({{20, 4, "U"}, {28, 4, ""}}, target).empty());
    // Differing neighbours 2 deg apart: found already.
    EXPECT_TRUE(refinement({{20, 4, "U"}, {22, 4, "R"}}, target).empty());
    // 8 deg apart: the midpoint; 6 apart: the grid angle nearest the middle (from 20 by 2).
    EXPECT_EQ(refinement({{20, 4, "U"}, {28, 4, "R"}}, target),
              (std::vector<std::pair<double, double>>{{24, 4}}));
    const auto six = refinement({{20, 4, "U"}, {26, 4, "R"}}, target);
    ASSERT_EQ(six.size(), 1u);
    EXPECT_TRUE(six[0].first == 22 || six[0].first == 24) << six[0].first;
    // Along H at one angle: the listed holdup between them (6), with the new row's
    // neighbours in angle where both rows around it have points (each row one regime).
    auto column = refinement(
        {{24, 4, "R"}, {24, 8, "S"}, {20, 4, "R"}, {20, 8, "S"}, {28, 4, "R"}, {28, 8, "S"}},
        target);
    std::sort(column.begin(), column.end());
    EXPECT_EQ(column, (std::vector<std::pair<double, double>>{{20, 6}, {24, 6}, {28, 6}}));
    // Holdups 4 and 6 differ but none is listed between them: found already.
    EXPECT_TRUE(refinement({{24, 4, "R"}, {24, 6, "S"}}, target).empty());
}
