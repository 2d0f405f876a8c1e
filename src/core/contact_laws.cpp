#include "core/contact_laws.hpp"

#include <stdexcept>

namespace chuteflow::core {

ContactLaws make_contact_laws(const ContactMaterial& grain, const ContactMaterial& boundary,
                              double dt) {
    if (grain.law != boundary.law)
        throw std::invalid_argument("grain and boundary contacts must use the same contact law");
    if (!(grain.rolling_friction >= 0.0) || !(boundary.rolling_friction >= 0.0))
        throw std::invalid_argument("rolling friction must not be negative");
    const bool rolling = grain.rolling_friction > 0.0 || boundary.rolling_friction > 0.0;
    const auto pair = [&]<class Law>() -> ContactLaws {
        return LawPair<Law>{Law(grain, dt), Law(boundary, dt)};
    };
    if (grain.law == ContactLawKind::hertz)
        return rolling ? pair.template operator()<WithRolling<HertzMindlin>>()
                       : pair.template operator()<HertzMindlin>();
    return rolling ? pair.template operator()<WithRolling<LinearSpringDashpot>>()
                   : pair.template operator()<LinearSpringDashpot>();
}

HistoryLayout history_layout(const ContactLaws& laws) {
    return std::visit([]<class Law>(const LawPair<Law>&) { return history_layout<Law>(); }, laws);
}

} // namespace chuteflow::core
