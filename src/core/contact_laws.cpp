#include "core/contact_laws.hpp"

#include <stdexcept>

namespace chuteflow::core {

ContactLaws make_contact_laws(const ContactMaterial& grain, const ContactMaterial& wall,
                              double dt) {
    if (grain.model != wall.model)
        throw std::invalid_argument("grain and wall contacts must use the same contact law");
    switch (grain.model) {
    case ContactModel::hertz:
        return LawPair<HertzMindlin>{HertzMindlin(grain, dt), HertzMindlin(wall, dt)};
    case ContactModel::linear:
        break;
    }
    return LawPair<LinearSpringDashpot>{LinearSpringDashpot(grain, dt),
                                        LinearSpringDashpot(wall, dt)};
}

} // namespace chuteflow::core
