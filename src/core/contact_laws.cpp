#include "core/contact_laws.hpp"

#include <stdexcept>

namespace chuteflow::core {

ContactLaws make_contact_laws(const ContactMaterial& grain, const ContactMaterial& boundary,
                              double dt) {
    if (grain.model != boundary.model)
        throw std::invalid_argument("grain and boundary contacts must use the same contact law");
    switch (grain.model) {
    case ContactModel::hertz:
        return LawPair<HertzMindlin>{HertzMindlin(grain, dt), HertzMindlin(boundary, dt)};
    case ContactModel::linear:
        break;
    }
    return LawPair<LinearSpringDashpot>{LinearSpringDashpot(grain, dt),
                                        LinearSpringDashpot(boundary, dt)};
}

} // namespace chuteflow::core
