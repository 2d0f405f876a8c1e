#include "core/contact_pass.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <variant>

namespace chuteflow::core {

ContactPass::ContactPass(const EngineParams& params, double max_radius)
    : channel_(params.channel),
      laws_(make_contact_laws(params.grain_contact, params.boundary_contact, params.dt)),
      boundaries_(params, max_radius) {}

// The run's law is looked up here, once per chunk of rows; the loops below are compiled for
// each law.
void ContactPass::rows(EngineState& s, std::size_t first, std::size_t last, std::size_t end,
                       ThreadLoads& l, bool record) const {
    std::visit([&](const auto& laws) { rows(laws, s, first, last, end, l, record); }, laws_);
}

template <class Law>
void ContactPass::rows(const LawPair<Law>& laws, EngineState& s, std::size_t first,
                       std::size_t last, std::size_t end, ThreadLoads& l, bool record) const {
    ContactBatch& batch = l.batch;
    gather<Law>(s, first, last, batch);
    l.max_overlap = std::max(l.max_overlap, batch.evaluate(laws.grain));
    add_loads(laws.boundary, s, first, last, end, l, record);
}

// Pass 1 of the rows [first, last): the touching pairs' states into the batch (row by row,
// in list order), the open pairs' histories forgotten.
template <class Law>
void ContactPass::gather(EngineState& s, std::size_t first, std::size_t last,
                         ContactBatch& batch) const {
    // Local restrict pointers: the stores below cannot alias the arrays' own pointers, so the
    // compiler need not reload them for every pair.
    const double* __restrict x = s.particles.x.data();
    const double* __restrict y = s.particles.y.data();
    const double* __restrict z = s.particles.z.data();
    const double* __restrict vx = s.particles.vx.data();
    const double* __restrict vy = s.particles.vy.data();
    const double* __restrict vz = s.particles.vz.data();
    const double* __restrict wx = s.particles.wx.data();
    const double* __restrict wy = s.particles.wy.data();
    const double* __restrict wz = s.particles.wz.data();
    const double* __restrict radius = s.particles.radius.data();
    const double* __restrict mass = s.particles.mass.data();
    const std::uint32_t* __restrict partner = s.list.partners().data();
    const std::uint32_t* __restrict row_start = s.list.row_starts().data();
    constexpr int kHistory = Law::kHistory;
    std::array<double* __restrict, kHistory> history;
    for (int h = 0; h < kHistory; ++h) history[h] = s.list.history().component(h);
    const Channel ch = channel_;
    using B = ContactBatch;
    constexpr std::size_t w = B::kWidth;
    batch.reset<Law>(row_start[last] - row_start[first], last - first);
    std::uint32_t* __restrict pair = batch.pair.data();
    std::uint32_t* __restrict other = batch.partner.data();
    // The count lives in a register (not the batch) while the rows are scanned.
    std::size_t n = 0;
    for (std::size_t i = first; i < last; ++i) {
        const double xi = x[i], yi = y[i], zi = z[i], ri = radius[i], mi = mass[i];
        const Vec3 vi{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], wz[i]};
        const std::uint32_t row_end = row_start[i + 1];
        for (std::uint32_t k = row_start[i]; k < row_end; ++k) {
            const std::uint32_t j = partner[k];
            double dx = xi - x[j], dy = yi - y[j];
            const double dz = zi - z[j];
            ch.minimum_image(dx, dy);
            const double r2 = dx * dx + dy * dy + dz * dz;
            const double rj = radius[j], contact = ri + rj;
            if (r2 >= contact * contact) {
                // Contact open: history forgotten, stored only if it is not already +0 (bit
                // patterns: a -0 is reset too), so that the lines of a gas's open pairs are
                // not written back every step.
                std::uint64_t bits = 0;
                for (int h = 0; h < kHistory; ++h)
                    bits |= std::bit_cast<std::uint64_t>(history[h][k]);
                if (bits != 0)
                    for (int h = 0; h < kHistory; ++h) history[h][k] = 0.0;
                continue;
            }
            pair[n] = k;
            other[n] = j;
            double* __restrict c = batch.at<Law>(n++);
            c[B::dx * w] = dx, c[B::dy * w] = dy, c[B::dz * w] = dz, c[B::r2 * w] = r2;
            c[B::ri * w] = ri, c[B::rj * w] = rj, c[B::mi * w] = mi, c[B::mj * w] = mass[j];
            c[B::vix * w] = vi.x, c[B::viy * w] = vi.y, c[B::viz * w] = vi.z;
            c[B::wix * w] = wi.x, c[B::wiy * w] = wi.y, c[B::wiz * w] = wi.z;
            c[B::vjx * w] = vx[j], c[B::vjy * w] = vy[j], c[B::vjz * w] = vz[j];
            c[B::wjx * w] = wx[j], c[B::wjy * w] = wy[j], c[B::wjz * w] = wz[j];
            for (int h = 0; h < kHistory; ++h) c[(B::kHistoryField + h) * w] = history[h][k];
        }
        batch.end_row(n);
    }
}

// Pass 3 of the rows [first, last): the batch's loads added row by row in list order (each
// row followed by its grain's wall contacts: the grain's loads are complete for this thread
// once its row is done, a half list's later rows never reaching it), the histories stored.
// The loads on grains below `end` go to the particles, those past it to `l`'s interface.
template <class Law>
void ContactPass::add_loads(const Law& boundary_law, EngineState& s, std::size_t first,
                            std::size_t last, std::size_t end, ThreadLoads& l, bool record) const {
    const ContactBatch& batch = l.batch;
    using B = ContactBatch;
    const double* __restrict radius = s.particles.radius.data();
    constexpr int kHistory = Law::kHistory;
    std::array<double* __restrict, kHistory> history;
    for (int h = 0; h < kHistory; ++h) history[h] = s.list.history().component(h);
    constexpr int kRolling = B::Layout<Law>::kRollingField;
    // Loads on the block's own grains, and on the interface past it (index grain - end).
    double* __restrict fx = s.particles.fx.data();
    double* __restrict fy = s.particles.fy.data();
    double* __restrict fz = s.particles.fz.data();
    double* __restrict tx = s.particles.tx.data();
    double* __restrict ty = s.particles.ty.data();
    double* __restrict tz = s.particles.tz.data();
    double* __restrict lfx = l.fx.data();
    double* __restrict lfy = l.fy.data();
    double* __restrict lfz = l.fz.data();
    double* __restrict ltx = l.tx.data();
    double* __restrict lty = l.ty.data();
    double* __restrict ltz = l.tz.data();
    constexpr std::size_t w = B::kWidth;
    const std::uint32_t* __restrict pair = batch.pair.data();
    const std::uint32_t* __restrict other = batch.partner.data();
    double max_overlap = 0.0; // the walls'
    std::size_t e = 0;
    for (std::size_t i = first; i < last; ++i) {
        const double ri = radius[i];
        const std::size_t row_end = batch.row_end(i - first);
        // A row without contacts leaves its grain's loads as they are.
        const bool touched = e < row_end;
        Vec3 fi{}, ti{};
        for (; e < row_end; ++e) {
            const std::uint32_t k = pair[e], j = other[e];
            const double* __restrict c = batch.at<Law>(e);
            for (int h = 0; h < kHistory; ++h) history[h][k] = c[(B::kHistoryField + h) * w];
            const Vec3 force{c[B::fx * w], c[B::fy * w], c[B::fz * w]};
            const Vec3 torque_per_radius{c[B::tx * w], c[B::ty * w], c[B::tz * w]};
            fi += force;
            ti += ri * torque_per_radius;
            Vec3 tj = c[B::rj * w] * torque_per_radius;
            if constexpr (Law::kRolling) { // the couple: on i, and minus it on j
                const Vec3 couple{c[kRolling * w], c[(kRolling + 1) * w], c[(kRolling + 2) * w]};
                ti += couple;
                tj = tj - couple;
            }
            if (record) // the branch from i to j: minus the separation i - j
                l.contacts.push_back({static_cast<std::uint32_t>(i),
                                      j,
                                      force,
                                      {-c[B::dx * w], -c[B::dy * w], -c[B::dz * w]}});
            // The reaction on j: into the block's loads, or past it into the interface.
            const auto react = [&](double* ax, double* ay, double* az, double* bx, double* by,
                                   double* bz, std::size_t q) {
                ax[q] -= force.x;
                ay[q] -= force.y;
                az[q] -= force.z;
                bx[q] += tj.x;
                by[q] += tj.y;
                bz[q] += tj.z;
            };
            if (j < end)
                react(fx, fy, fz, tx, ty, tz, j);
            else
                react(lfx, lfy, lfz, ltx, lty, ltz, j - end);
        }
        const bool boundaries = boundaries_.may_touch(s.particles, i, s.boundary_history);
        if (!touched && !boundaries) continue; // the grain's loads stay as they are
        Vec3 force{fx[i], fy[i], fz[i]}, torque{tx[i], ty[i], tz[i]};
        if (touched) {
            force += fi;
            torque += ti;
        }
        if (boundaries) {
            BoundaryLoads out{force, torque, l.boundary, max_overlap,
                              record ? &l.contacts : nullptr};
            boundaries_.contacts(boundary_law, s.particles, i, s.boundary_history, out);
        }
        fx[i] = force.x;
        fy[i] = force.y;
        fz[i] = force.z;
        tx[i] = torque.x;
        ty[i] = torque.y;
        tz[i] = torque.z;
    }
    l.max_overlap = std::max(l.max_overlap, max_overlap);
}

} // namespace chuteflow::core
