#pragma once
// A bumpy base: fixed spheres of one radius glued on the plane z = 0 (centres at z = r_b),
// touching the flow through the wall law. They are part of the base, not grains: they never
// move, and the forces on them are the base force. Looked up through a 2-D grid of cells at
// least one contact reach (r_max + r_b) wide, so that a grain's candidates are in the 3 x 3
// cells around it.
#include "core/channel.hpp"
#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace chuteflow::core {

// The glued grains, as data (EngineParams carries them; setup/glued_monolayer.* makes them).
struct BaseGrains {
    std::vector<double> x, y; // centres; z = radius
    double radius = 0.0;
    bool empty() const { return x.empty(); }
};

// The separation of a point (x, y, z) from glued grain b's centre (minimum-imaged): a grain
// of radius r there touches b while its squared length is below (r + base.radius)^2.
inline Vec3 glued_separation(const Channel& channel, const BaseGrains& base, std::uint32_t b,
                             double x, double y, double z) {
    double dx = x - base.x[b], dy = y - base.y[b];
    channel.minimum_image(dx, dy);
    return {dx, dy, z - base.radius};
}

class BaseLookup {
public:
    BaseLookup() = default;
    // `reach`: the largest centre distance in x-y at which a grain can touch a base grain.
    BaseLookup(const Channel& channel, const BaseGrains& base, double reach);

    // Calls f(b) for each base grain b within the 3 x 3 cells around (x, y), in a fixed order
    // (each cell once, also where a periodic axis has fewer than 3 cells).
    template <class F>
    void for_each_candidate(double x, double y, F&& f) const {
        const int cx = cell_x(x), cy = cell_y(y);
        for (int dy = -1; dy <= 1; ++dy) {
            int ky = cy + dy;
            if (periodic_y_) {
                if (ny_ < 3 && dy != 0 && (dy == 1 || ny_ == 1)) continue;
                ky = (ky + ny_) % ny_;
            } else if (ky < 0 || ky >= ny_) {
                continue;
            }
            for (int dx = -1; dx <= 1; ++dx) {
                if (nx_ < 3 && dx != 0 && (dx == 1 || nx_ == 1)) continue;
                const int kx = (cx + dx + nx_) % nx_;
                const std::size_t c = static_cast<std::size_t>(ky) * nx_ + kx;
                for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(members_[k]);
            }
        }
    }

private:
    int cell_x(double x) const;
    int cell_y(double y) const;
    double length_ = 0, width_ = 0;
    bool periodic_y_ = false;
    int nx_ = 0, ny_ = 0;
    std::vector<std::uint32_t> start_, members_;
};

} // namespace chuteflow::core
