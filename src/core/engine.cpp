#include "core/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace chuteflow::core {

namespace {
std::string describe_grain(const Particles& p, std::size_t i) {
    std::ostringstream s;
    s << "grain " << p.id[i] << " at (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i] << ")";
    return s.str();
}

template <typename T>
void permute_vector(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
    std::vector<T> out(v.size());
    for (std::size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
    v.swap(out);
}
} // namespace

Engine::Engine(const EngineParams& params, Particles initial)
    : params_(params), p_(std::move(initial)), grain_law_(params.grain_contact, params.dt),
      wall_law_(params.wall_contact, params.dt) {
    if (params_.threads < 1) throw std::invalid_argument("threads must be at least 1");
    if (!(params_.dt > 0.0)) throw std::invalid_argument("dt must be positive");
    if (!(params_.skin > 0.0)) throw std::invalid_argument("skin must be positive");
    if (p_.size() == 0) throw std::invalid_argument("no grains");
    if (p_.size() >= UINT32_MAX) throw std::invalid_argument("too many grains");
    max_radius_ = *std::max_element(p_.radius.begin(), p_.radius.end());
    const double range = 2.0 * max_radius_ + params_.skin;
    // A pair must see a single periodic image of its partner.
    if (params_.channel.length < 2.0 * range)
        throw std::invalid_argument("channel length must be at least twice the largest "
                                    "diameter plus skin");
    if (params_.channel.periodic_y && params_.channel.width < 2.0 * range)
        throw std::invalid_argument("periodic width must be at least twice the largest "
                                    "diameter plus skin");

    const std::size_t n = p_.size();
    for (int w = 0; w < WallShear::kWalls; ++w) {
        wall_shear_.x[w].assign(n, 0.0);
        wall_shear_.y[w].assign(n, 0.0);
        wall_shear_.z[w].assign(n, 0.0);
    }
    loads_.resize(params_.threads);
    for (auto& l : loads_)
        for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz}) a->assign(n, 0.0);
    rebuild();
    compute_forces();
}

void Engine::check_positions() const {
    const auto& ch = params_.channel;
    for (std::size_t i = 0; i < p_.size(); ++i) {
        const bool finite = std::isfinite(p_.x[i]) && std::isfinite(p_.y[i]) &&
                            std::isfinite(p_.z[i]) && std::isfinite(p_.vx[i]) &&
                            std::isfinite(p_.vy[i]) && std::isfinite(p_.vz[i]);
        if (!finite)
            throw SimulationFault("grain " + std::to_string(p_.id[i]) +
                                  " has a non-finite position or velocity: the integration "
                                  "blew up; lower run.dt or check contact.stiffness");
        if (p_.z[i] < 0.0)
            throw SimulationFault(describe_grain(p_, i) +
                                  " passed through the base: contacts are under-resolved; "
                                  "lower run.dt or raise contact.stiffness");
        if (!ch.periodic_y && (p_.y[i] < 0.0 || p_.y[i] > ch.width))
            throw SimulationFault(describe_grain(p_, i) +
                                  " passed through a side wall: contacts are under-resolved; "
                                  "lower run.dt or raise contact.stiffness");
    }
}

void Engine::rebuild() {
    check_positions();
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i) params_.channel.wrap(p_.x[i], p_.y[i]);
    grid_.bin(p_, params_.channel, 2.0 * max_radius_ + params_.skin);
    const auto& order = grid_.order();
    p_.permute(order);
    for (int w = 0; w < WallShear::kWalls; ++w) {
        permute_vector(wall_shear_.x[w], order);
        permute_vector(wall_shear_.y[w], order);
        permute_vector(wall_shear_.z[w], order);
    }
    list_.rebuild(p_, grid_, params_.channel, params_.skin, order);
    x0_ = p_.x;
    y0_ = p_.y;
    z0_ = p_.z;
    ++rebuilds_;
}

void Engine::advance(std::uint64_t steps, std::span<Observer* const> observers) {
    const double dt = params_.dt, half = 0.5 * dt;
    const double limit2 = 0.25 * params_.skin * params_.skin;
    const std::size_t n = p_.size();
    Particles& p = p_;
    for (std::uint64_t s = 0; s < steps; ++s) {
        const BoundaryForces before = boundary_;
        int stale = 0;
#pragma omp parallel for num_threads(params_.threads) schedule(static) reduction(| : stale)
        for (std::size_t i = 0; i < n; ++i) {
            const double hm = half * p.inv_mass[i], hi = half * p.inv_inertia[i];
            p.vx[i] += hm * p.fx[i];
            p.vy[i] += hm * p.fy[i];
            p.vz[i] += hm * p.fz[i];
            p.wx[i] += hi * p.tx[i];
            p.wy[i] += hi * p.ty[i];
            p.wz[i] += hi * p.tz[i];
            p.x[i] += dt * p.vx[i];
            p.y[i] += dt * p.vy[i];
            p.z[i] += dt * p.vz[i];
            const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
            // Written so that a NaN also asks for a rebuild, where it is reported.
            stale |= !(dx * dx + dy * dy + dz * dz <= limit2);
        }
        if (stale) rebuild();
        compute_forces();
#pragma omp parallel for num_threads(params_.threads) schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const double hm = half * p.inv_mass[i], hi = half * p.inv_inertia[i];
            p.vx[i] += hm * p.fx[i];
            p.vy[i] += hm * p.fy[i];
            p.vz[i] += hm * p.fz[i];
            p.wx[i] += hi * p.tx[i];
            p.wy[i] += hi * p.ty[i];
            p.wz[i] += hi * p.tz[i];
        }
        ++step_;
        if (!observers.empty()) {
            StepView v = view();
            v.step_boundary_forces = {0.5 * (before.base + boundary_.base),
                                      0.5 * (before.walls + boundary_.walls)};
            for (Observer* o : observers) o->on_step(v);
        }
    }
}

StepView Engine::view() const {
    return {step_, time(), params_.dt, p_, params_.gravity, boundary_};
}

void Engine::compute_forces() {
    const std::size_t n = p_.size();
    const int threads = params_.threads;
    const Vec3 g = params_.gravity;
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
        ThreadLoads& l = loads_[t];
        for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz})
            std::fill(a->begin(), a->end(), 0.0);
        l.boundary = {};
        l.max_overlap = 0.0;
        pair_forces(t, begin, end);
        wall_forces(t, begin, end);
#pragma omp barrier
        // Sum the threads' contributions in a fixed order: bitwise reproducible.
        for (std::size_t i = begin; i < end; ++i) {
            double fx = p_.mass[i] * g.x, fy = p_.mass[i] * g.y, fz = p_.mass[i] * g.z;
            double tx = 0.0, ty = 0.0, tz = 0.0;
            for (int u = 0; u < threads; ++u) {
                const ThreadLoads& o = loads_[u];
                fx += o.fx[i];
                fy += o.fy[i];
                fz += o.fz[i];
                tx += o.tx[i];
                ty += o.ty[i];
                tz += o.tz[i];
            }
            p_.fx[i] = fx;
            p_.fy[i] = fy;
            p_.fz[i] = fz;
            p_.tx[i] = tx;
            p_.ty[i] = ty;
            p_.tz[i] = tz;
        }
    }
    boundary_ = {};
    max_overlap_ = 0.0;
    for (const ThreadLoads& l : loads_) {
        boundary_.base += l.boundary.base;
        boundary_.walls += l.boundary.walls;
        max_overlap_ = std::max(max_overlap_, l.max_overlap);
    }
    if (max_overlap_ > params_.max_overlap_fraction) {
        std::ostringstream s;
        s << "an overlap reached " << max_overlap_ << " of a grain diameter at t = " << time()
          << " (bound " << params_.max_overlap_fraction
          << "): contacts are too soft for these impacts; raise contact.stiffness or lower "
             "run.dt";
        throw SimulationFault(s.str());
    }
}

void Engine::pair_forces(int thread, std::size_t begin, std::size_t end) {
    ThreadLoads& l = loads_[thread];
    const Particles& p = p_;
    const Channel ch = params_.channel;
    double* sx = list_.shear_x();
    double* sy = list_.shear_y();
    double* sz = list_.shear_z();
    double max_overlap = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
        const Vec3 xi{p.x[i], p.y[i], p.z[i]}, vi{p.vx[i], p.vy[i], p.vz[i]};
        const Vec3 wi{p.wx[i], p.wy[i], p.wz[i]};
        const double ri = p.radius[i], mi = p.mass[i];
        Vec3 fi{}, ti{};
        for (std::uint32_t k = list_.row_begin(i); k < list_.row_end(i); ++k) {
            const std::uint32_t j = list_.partner(k);
            double dx = xi.x - p.x[j], dy = xi.y - p.y[j];
            const double dz = xi.z - p.z[j];
            ch.minimum_image(dx, dy);
            const double r2 = dx * dx + dy * dy + dz * dz;
            const double rj = p.radius[j], contact = ri + rj;
            if (r2 >= contact * contact) {
                sx[k] = sy[k] = sz[k] = 0.0; // contact broken: history forgotten
                continue;
            }
            const double r = std::sqrt(r2);
            const Vec3 nrm = (1.0 / r) * Vec3{dx, dy, dz};
            const Vec3 wsum = ri * wi + rj * Vec3{p.wx[j], p.wy[j], p.wz[j]};
            const Vec3 vrel = vi - Vec3{p.vx[j], p.vy[j], p.vz[j]} - cross(wsum, nrm);
            const double mj = p.mass[j];
            Vec3 shear{sx[k], sy[k], sz[k]};
            const ContactLoad c =
                grain_law_.apply({nrm, contact - r, vrel, mi * mj / (mi + mj)}, shear);
            sx[k] = shear.x;
            sy[k] = shear.y;
            sz[k] = shear.z;
            fi += c.force;
            ti += ri * c.torque_per_radius;
            l.fx[j] -= c.force.x;
            l.fy[j] -= c.force.y;
            l.fz[j] -= c.force.z;
            l.tx[j] += rj * c.torque_per_radius.x;
            l.ty[j] += rj * c.torque_per_radius.y;
            l.tz[j] += rj * c.torque_per_radius.z;
            max_overlap = std::max(max_overlap, (contact - r) / (2.0 * std::min(ri, rj)));
        }
        l.fx[i] += fi.x;
        l.fy[i] += fi.y;
        l.fz[i] += fi.z;
        l.tx[i] += ti.x;
        l.ty[i] += ti.y;
        l.tz[i] += ti.z;
    }
    l.max_overlap = std::max(l.max_overlap, max_overlap);
}

void Engine::wall_forces(int thread, std::size_t begin, std::size_t end) {
    ThreadLoads& l = loads_[thread];
    const Particles& p = p_;
    const double width = params_.channel.width;
    const int walls = params_.channel.periodic_y ? 1 : WallShear::kWalls;
    static constexpr Vec3 kNormal[WallShear::kWalls] = {{0, 0, 1}, {0, 1, 0}, {0, -1, 0}};
    double max_overlap = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
        const double r = p.radius[i];
        const double distance[WallShear::kWalls] = {p.z[i], p.y[i], width - p.y[i]};
        for (int w = 0; w < walls; ++w) {
            auto& shx = wall_shear_.x[w];
            auto& shy = wall_shear_.y[w];
            auto& shz = wall_shear_.z[w];
            if (distance[w] >= r) {
                shx[i] = shy[i] = shz[i] = 0.0;
                continue;
            }
            const Vec3 nrm = kNormal[w];
            const Vec3 vrel = Vec3{p.vx[i], p.vy[i], p.vz[i]} -
                              r * cross(Vec3{p.wx[i], p.wy[i], p.wz[i]}, nrm);
            Vec3 shear{shx[i], shy[i], shz[i]};
            const ContactLoad c = wall_law_.apply({nrm, r - distance[w], vrel, p.mass[i]}, shear);
            shx[i] = shear.x;
            shy[i] = shear.y;
            shz[i] = shear.z;
            l.fx[i] += c.force.x;
            l.fy[i] += c.force.y;
            l.fz[i] += c.force.z;
            l.tx[i] += r * c.torque_per_radius.x;
            l.ty[i] += r * c.torque_per_radius.y;
            l.tz[i] += r * c.torque_per_radius.z;
            Vec3& on_boundary = (w == 0) ? l.boundary.base : l.boundary.walls;
            on_boundary += -c.force;
            max_overlap = std::max(max_overlap, (r - distance[w]) / (2.0 * r));
        }
    }
    l.max_overlap = std::max(l.max_overlap, max_overlap);
}

} // namespace chuteflow::core
