#include "core/contact_laws.hpp"

#include <stdexcept>

namespace chuteflow::core {

ContactLaws make_contact_laws(const ContactMaterial& grain, const ContactMaterial& boundary,
                              double dt) {
    if (grain.law != boundary.law)
        throw std::invalid_argument("grain and boundary contacts must use the same contact law");
    switch (grain.law) {
    case ContactLawKind::hertz:
        return LawPair<HertzMindlin>{HertzMindlin(grain, dt), HertzMindlin(boundary, dt)};
    case ContactLawKind::linear:
        break;
    }
    return LawPair<LinearSpringDashpot>{LinearSpringDashpot(grain, dt),
                                        LinearSpringDashpot(boundary, dt)};
}

} // namespace chuteflow::core
