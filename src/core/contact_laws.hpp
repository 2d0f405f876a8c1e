#pragma once
// The contact laws a run can choose ([contact] law), each a value type behind the interface
// of core/contact_law.hpp. A run holds one pair (grain-grain, grain-boundary) of the same law;
// the loops visit the pair once per chunk of rows and run templated on its type.
#include "core/contact_history.hpp"
#include "core/contact_law.hpp"
#include "core/hertz_mindlin.hpp"
#include "core/linear_spring_dashpot.hpp"
#include "core/rolling_resistance.hpp"

#include <variant>

namespace chuteflow::core {

template <class Law>
struct LawPair {
    Law grain;    // grain-grain
    Law boundary; // grain-base, grain-side wall and glued base grains (the [wall] material)
};

// Each law, and each with the rolling couple (chosen when either material has a rolling
// friction: both contacts then carry the rolling history).
using ContactLaws =
    std::variant<LawPair<LinearSpringDashpot>, LawPair<HertzMindlin>,
                 LawPair<WithRolling<LinearSpringDashpot>>, LawPair<WithRolling<HertzMindlin>>>;

// The pair for the two materials (which must name the same model).
ContactLaws make_contact_laws(const ContactMaterial& grain, const ContactMaterial& boundary,
                              double dt);

// The shape of the laws' contact history (the stores' layout).
template <class Law>
HistoryLayout history_layout() {
    HistoryLayout layout;
    layout.components = Law::kHistory;
    for (int h = 0; h < Law::kHistory; ++h) layout.swap_sign[h] = Law::kSwapSign[h];
    return layout;
}
HistoryLayout history_layout(const ContactLaws& laws);

} // namespace chuteflow::core
