#include "core/reference_stepper.hpp"

#include "core/boundary_history.hpp"
#include "core/contact_kinematics.hpp"
#include "core/glued_bed.hpp"
#include "core/plane_wall.hpp"

#include <algorithm>
#include <cmath>

namespace chuteflow::core {

ReferenceStepper::ReferenceStepper(const EngineParams& params, Particles initial)
    : params_(params), p_(std::move(initial)),
      laws_(make_contact_laws(params.grain_contact, params.boundary_contact, params.dt)),
      boundaries_(params, largest_radius(p_)) {
    compute_loads();
}

void ReferenceStepper::kick(double half_dt) {
    for (std::size_t i = 0; i < p_.size(); ++i) {
        p_.vx[i] += half_dt * p_.fx[i] * p_.inv_mass[i];
        p_.vy[i] += half_dt * p_.fy[i] * p_.inv_mass[i];
        p_.vz[i] += half_dt * p_.fz[i] * p_.inv_mass[i];
        p_.wx[i] += half_dt * p_.tx[i] * p_.inv_inertia[i];
        p_.wy[i] += half_dt * p_.ty[i] * p_.inv_inertia[i];
        p_.wz[i] += half_dt * p_.tz[i] * p_.inv_inertia[i];
    }
}

void ReferenceStepper::step() {
    const double dt = params_.dt;
    kick(0.5 * dt);
    for (std::size_t i = 0; i < p_.size(); ++i) {
        p_.x[i] += dt * p_.vx[i];
        p_.y[i] += dt * p_.vy[i];
        p_.z[i] += dt * p_.vz[i];
        params_.channel.wrap(p_.x[i], p_.y[i]);
    }
    compute_loads();
    kick(0.5 * dt);
}

void ReferenceStepper::compute_loads() {
    std::visit([this](const auto& laws) { compute_loads(laws); }, laws_);
}

template <class Law>
void ReferenceStepper::compute_loads(const LawPair<Law>& laws) {
    Particles& p = p_;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 weight = p.mass[i] * params_.gravity;
        p.fx[i] = weight.x;
        p.fy[i] = weight.y;
        p.fz[i] = weight.z;
        p.tx[i] = p.ty[i] = p.tz[i] = 0.0;
    }
    const auto add = [&p](std::size_t i, const Vec3& f, const Vec3& t) {
        p.fx[i] += f.x;
        p.fy[i] += f.y;
        p.fz[i] += f.z;
        p.tx[i] += t.x;
        p.ty[i] += t.y;
        p.tz[i] += t.z;
    };
    // A contact's history from the previous step's map (zero for a new contact), into the
    // next step's map. Only touching pairs keep a history: the maps are rebuilt each step.
    const auto carried = [](const auto& old_map, auto& new_map, const auto& key) {
        History& kept = new_map[key];
        if (const auto old = old_map.find(key); old != old_map.end()) kept = old->second;
        LawHistory<Law> h;
        std::copy_n(kept.begin(), Law::kHistory, h.begin());
        return std::make_pair(&kept, h);
    };
    const auto keep = [](History* kept, const LawHistory<Law>& h) {
        std::copy(h.begin(), h.end(), kept->begin());
    };
    // Grain pairs: i the lower id, the normal from j to i.
    std::map<std::pair<std::uint32_t, std::uint32_t>, History> pairs;
    std::map<std::pair<std::uint32_t, int>, History> wall_pairs;
    for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = a + 1; b < n; ++b) {
            const std::size_t i = p.id[a] < p.id[b] ? a : b, j = i == a ? b : a;
            double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
            const double dz = p.z[i] - p.z[j];
            params_.channel.minimum_image(dx, dy);
            const double ri = p.radius[i], rj = p.radius[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= (ri + rj) * (ri + rj)) continue; // open: its history is not carried on
            const double r = std::sqrt(r2);
            auto [kept, history] = carried(pair_history_, pairs, std::make_pair(p.id[i], p.id[j]));
            const ContactLoad c =
                grain_pair_load(laws.grain, {dx, dy, dz}, r, ri, rj, {p.vx[i], p.vy[i], p.vz[i]},
                                {p.wx[i], p.wy[i], p.wz[i]}, {p.vx[j], p.vy[j], p.vz[j]},
                                {p.wx[j], p.wy[j], p.wz[j]}, p.mass[i], p.mass[j], history);
            keep(kept, history);
            add(i, c.force, ri * c.torque_per_radius + c.rolling_torque);
            add(j, -c.force, rj * c.torque_per_radius - c.rolling_torque);
        }
    }
    // The base and the side walls (the engine's planes, in its slot order).
    boundary_ = {};
    const ChannelPlanes& planes = boundaries_.planes;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = p.radius[i];
        for (int w = 0; w < static_cast<int>(planes.count); ++w) {
            const PlaneWall& plane = planes.plane[static_cast<std::size_t>(w)];
            const double distance = plane.distance(p.x[i], p.y[i], p.z[i]);
            if (distance >= r) continue;
            auto [kept, history] = carried(wall_history_, wall_pairs, std::make_pair(p.id[i], w));
            const ContactLoad c =
                plane_load(laws.boundary, plane.normal, distance, r, {p.vx[i], p.vy[i], p.vz[i]},
                           {p.wx[i], p.wy[i], p.wz[i]}, p.mass[i], history);
            keep(kept, history);
            add(i, c.force, r * c.torque_per_radius + c.rolling_torque);
            boundary_.on(plane.body) += -c.force;
        }
    }
    // The glued grains of a bumpy base (every one tested), with the wall law.
    const GluedBed& bed = boundaries_.bed;
    const BaseGrains& base = bed.grains();
    for (std::size_t i = 0; i < n; ++i) {
        const double r = p.radius[i], rb = base.radius;
        for (std::uint32_t b = 0; b < base.x.size(); ++b) {
            const Vec3 sep = bed.separation(b, p.x[i], p.y[i], p.z[i]);
            const double d2 = norm2(sep);
            if (d2 >= (r + rb) * (r + rb)) continue;
            const double d = std::sqrt(d2);
            // Keys 3, 4, ...: after the three walls.
            auto [kept, history] =
                carried(wall_history_, wall_pairs,
                        std::make_pair(p.id[i], BoundaryHistory::kPlanes + static_cast<int>(b)));
            const ContactLoad c =
                glued_sphere_load(laws.boundary, sep, d, r, rb, {p.vx[i], p.vy[i], p.vz[i]},
                                  {p.wx[i], p.wy[i], p.wz[i]}, p.mass[i], history);
            keep(kept, history);
            add(i, c.force, r * c.torque_per_radius + c.rolling_torque);
            boundary_.base += -c.force;
        }
    }
    pair_history_.swap(pairs);
    wall_history_.swap(wall_pairs);
}

} // namespace chuteflow::core
