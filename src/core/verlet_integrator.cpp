#include "core/verlet_integrator.hpp"

#include <algorithm>

namespace chuteflow::core {

namespace {
// The grains' velocities, spins and loads, with the masses and inertias a kick reads: the
// element operations shared by the kick-drift pass, the finishing half kick and the load
// reset. (The loops using them are `omp simd`: they vectorise whatever the aliasing.)
struct KickArrays {
    double *vx, *vy, *vz, *wx, *wy, *wz;
    double *fx, *fy, *fz, *tx, *ty, *tz;
    const double *inv_mass, *inv_inertia, *mass;

    explicit KickArrays(Particles& p)
        : vx(p.vx.data()), vy(p.vy.data()), vz(p.vz.data()), wx(p.wx.data()), wy(p.wy.data()),
          wz(p.wz.data()), fx(p.fx.data()), fy(p.fy.data()), fz(p.fz.data()), tx(p.tx.data()),
          ty(p.ty.data()), tz(p.tz.data()), inv_mass(p.inv_mass.data()),
          inv_inertia(p.inv_inertia.data()), mass(p.mass.data()) {}

    // A half kick of grain i over time h: v += h F / m, w += h T / I. Always inlined: the
    // `omp simd` loops vectorise only with it in their body (left to the inliner's budget,
    // which the laws' instantiations in this file use up, it was called per grain: measured
    // 1.3-1.5x slower steps).
    [[gnu::always_inline]] void kick(std::size_t i, double h) const {
        const double hm = h * inv_mass[i], hi = h * inv_inertia[i];
        vx[i] += hm * fx[i];
        vy[i] += hm * fy[i];
        vz[i] += hm * fz[i];
        wx[i] += hi * tx[i];
        wy[i] += hi * ty[i];
        wz[i] += hi * tz[i];
    }

    // Grain i's loads back to its weight alone.
    [[gnu::always_inline]] void reset_loads(std::size_t i, Vec3 g) const {
        fx[i] = mass[i] * g.x;
        fy[i] = mass[i] * g.y;
        fz[i] = mass[i] * g.z;
        tx[i] = ty[i] = tz[i] = 0.0;
    }
};
} // namespace

// Not inlined: every schedule runs this same code on the same chunks, so the displacement
// sums round alike.
template <bool kPendingKick, bool kExcursion>
[[gnu::noinline]] DisplacementSum VerletIntegrator::kick_drift(EngineState& s, std::size_t first,
                                                               std::size_t last, Vec3 c) const {
    const double dt = dt_, half = 0.5 * dt;
    const double limit2 = 0.25 * s.list_skin * s.list_skin;
    const Vec3 g = gravity_;
    const KickArrays k(s.particles);
    double* __restrict x = s.particles.x.data();
    double* __restrict y = s.particles.y.data();
    double* __restrict z = s.particles.z.data();
    const double* __restrict x0 = s.x0.data();
    const double* __restrict y0 = s.y0.data();
    const double* __restrict z0 = s.z0.data();
    int stale = 0;
    double sx = 0.0, sy = 0.0, sz = 0.0, excursion = 0.0;
#pragma omp simd reduction(| : stale) reduction(+ : sx, sy, sz) reduction(max : excursion)
    for (std::size_t i = first; i < last; ++i) {
        if constexpr (kPendingKick) k.kick(i, half);
        k.kick(i, half);
        // The loads are used up: start the next ones from gravity while the lines are in cache.
        k.reset_loads(i, g);
        x[i] += dt * k.vx[i];
        y[i] += dt * k.vy[i];
        z[i] += dt * k.vz[i];
        const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
        sx += dx;
        sy += dy;
        sz += dz;
        const double ex = dx - c.x, ey = dy - c.y, ez = dz - c.z;
        const double e2 = ex * ex + ey * ey + ez * ez;
        stale |= !(e2 <= limit2);
        if constexpr (kExcursion) excursion = std::max(excursion, e2);
    }
    return {{sx, sy, sz}, excursion, stale != 0};
}

template DisplacementSum VerletIntegrator::kick_drift<false, false>(EngineState&, std::size_t,
                                                                    std::size_t, Vec3) const;
template DisplacementSum VerletIntegrator::kick_drift<true, false>(EngineState&, std::size_t,
                                                                   std::size_t, Vec3) const;
template DisplacementSum VerletIntegrator::kick_drift<true, true>(EngineState&, std::size_t,
                                                                  std::size_t, Vec3) const;

void VerletIntegrator::kick(Particles& p, std::size_t first, std::size_t last, double h) const {
    const KickArrays k(p);
#pragma omp simd
    for (std::size_t i = first; i < last; ++i) k.kick(i, h);
}

void VerletIntegrator::reset_loads(Particles& p, std::size_t first, std::size_t last) const {
    const KickArrays k(p);
    for (std::size_t i = first; i < last; ++i) k.reset_loads(i, gravity_);
}

} // namespace chuteflow::core
