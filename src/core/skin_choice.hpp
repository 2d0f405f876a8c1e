#pragma once
// The Verlet skin an automatic-skin engine builds its next list with (EngineParams::skin = 0).
//
// A thicker skin lists more pairs (each checked for contact every step) and lasts longer
// (a list lasts until some grain has moved s/2 relative to the mean flow: its life grows in
// proportion to s at the grains' speeds). Dense beds and slow flows keep a list of 0.1 D for
// hundreds of steps; there a thicker skin only adds pairs (0.3 D: 20 % slower, measured on
// the dense and the deep bed, docs/performance.md), and a thinner one did not pay either
// (rebuilt every ~50 steps: 10 % slower on the protocol's dense flow). A supported flow's
// gas wears a list of 0.1 D out in ~14 steps, the rebuilds then taking a third of the time;
// there 0.3 D, lasting ~40 steps, was fastest (1.3x; 0.2 and 0.4 D slower). So the skin is
// chosen to make lists last kTargetSteps, never below 0.1 D: s' = s kTargetSteps / I for a
// list of skin s that lasted I steps, within a factor kMaxChange of s (a list's life
// fluctuates with its fastest grain: one short list must not make the next one thick).
//
// It only changes the speed: every skin gives the same forces (all touching pairs are
// listed). The choice depends on the trajectory alone (a step count), so a run stays
// reproducible bitwise for a given thread count.
#include <algorithm>
#include <cstdint>

namespace chuteflow::core {

struct SkinBounds {
    static constexpr double kInitial = 0.1; // D: the first list's
    static constexpr double kMin = 0.1;
    static constexpr double kMax = 0.5;
    double max = kMax; // at most kMax, less where the channel is short (see Engine)
};

inline constexpr double kTargetSteps = 40.0; // a list's life the skin aims at
inline constexpr double kMaxChange = 1.25;   // per rebuild

// The next list's skin, from the last one's skin and the steps it lasted.
inline double next_skin(double skin, std::uint64_t lasted_steps, SkinBounds bounds = {}) {
    const double top = std::max(SkinBounds::kMin, bounds.max);
    if (lasted_steps == 0) return std::clamp(skin, SkinBounds::kMin, top);
    const double target = std::clamp(skin * kTargetSteps / static_cast<double>(lasted_steps),
                                     skin / kMaxChange, skin * kMaxChange);
    return std::clamp(target, SkinBounds::kMin, top);
}

} // namespace chuteflow::core
