#pragma once
// Particle state as structure of arrays: each kernel streams only the arrays it needs,
// and the compiler can vectorise the per-grain loops (integrator, wall contacts).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace chuteflow::core {

// Reorders v by `order` (new index -> old index); `scratch` is reused storage.
template <typename T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order,
                 std::vector<T>& scratch) {
    scratch.resize(v.size());
    for (std::size_t i = 0; i < order.size(); ++i) scratch[i] = v[order[i]];
    v.swap(scratch);
}

struct Particles {
    // Kinematics.
    std::vector<double> x, y, z;    // centre position (D)
    std::vector<double> vx, vy, vz; // velocity (sqrt(gD))
    std::vector<double> wx, wy, wz; // angular velocity (sqrt(g/D))
    // Accumulated loads of the current step.
    std::vector<double> fx, fy, fz; // force (mg)
    std::vector<double> tx, ty, tz; // torque (mgD)
    // Constant properties.
    std::vector<double> radius;
    std::vector<double> mass;
    std::vector<double> inv_mass;
    std::vector<double> inv_inertia; // 1 / (m d^2 / 10)
    std::vector<std::uint32_t> id;   // stable identity: grains are re-ordered for locality

    std::size_t size() const { return x.size(); }

    // Adds a grain of diameter d with density 6/pi (so that a grain of diameter 1 has mass 1).
    void add(double px, double py, double pz, double pvx, double pvy, double pvz, double pwx,
             double pwy, double pwz, double diameter);

    // Applies `order` (new index -> old index) to every per-grain array.
    void permute(const std::vector<std::uint32_t>& order);
};

} // namespace chuteflow::core
