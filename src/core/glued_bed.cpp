#include "core/glued_bed.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace chuteflow::core {

BaseLookup::BaseLookup(const Channel& channel, const BaseGrains& base, double reach)
    : length_(channel.length), width_(channel.width), periodic_y_(channel.periodic_y),
      nx_(std::max(1, static_cast<int>(std::floor(channel.length / reach)))),
      ny_(std::max(1, static_cast<int>(std::floor(channel.width / reach)))) {
    std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    std::vector<std::size_t> cell(base.x.size());
    for (std::size_t b = 0; b < base.x.size(); ++b) {
        cell[b] = static_cast<std::size_t>(cell_y(base.y[b])) * nx_ + cell_x(base.x[b]);
        ++count[cell[b] + 1];
    }
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start_ = count;
    members_.resize(base.x.size());
    for (std::size_t b = 0; b < base.x.size(); ++b)
        members_[count[cell[b]]++] = static_cast<std::uint32_t>(b);
}

GluedBed::GluedBed(const Channel& channel, BaseGrains grains, double max_radius)
    : channel_(channel), grains_(std::move(grains)) {
    if (empty()) return;
    if (!(grains_.radius > 0.0) || grains_.x.size() != grains_.y.size() ||
        grains_.x.size() >= UINT32_MAX)
        throw std::invalid_argument("inconsistent bumpy base");
    lookup_ = BaseLookup(channel_, grains_, max_radius + grains_.radius);
    top_ = 2.0 * grains_.radius;
}

int BaseLookup::cell_x(double x) const {
    const double u = x - length_ * std::floor(x / length_);
    return std::min(nx_ - 1, static_cast<int>(u / length_ * nx_));
}

int BaseLookup::cell_y(double y) const {
    const double u = periodic_y_ ? y - width_ * std::floor(y / width_) : y;
    return std::clamp(static_cast<int>(u / width_ * ny_), 0, ny_ - 1);
}

} // namespace chuteflow::core
