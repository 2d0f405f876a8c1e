#include "core/engine.hpp"

#include "core/contact_kinematics.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>

namespace chuteflow::core {

namespace {
std::string describe_grain(const Particles& p, std::size_t i) {
    std::ostringstream s;
    s << "grain " << p.id[i] << " at (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i] << ")";
    return s.str();
}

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

Engine::Engine(const EngineParams& params, Particles initial)
    : params_(params), p_(std::move(initial)),
      laws_(make_contact_laws(params.grain_contact, params.boundary_contact, params.dt)),
      list_(history_layout(laws_)), planes_(channel_planes(params.channel)) {
    if (params_.threads < 1) throw std::invalid_argument("threads must be at least 1");
    if (!(params_.dt > 0.0)) throw std::invalid_argument("dt must be positive");
    if (!(params_.skin >= 0.0))
        throw std::invalid_argument("skin must be positive (or 0: automatic)");
    if (p_.size() == 0) throw std::invalid_argument("no grains");
    if (p_.size() >= UINT32_MAX) throw std::invalid_argument("too many grains");
    max_radius_ = *std::max_element(p_.radius.begin(), p_.radius.end());
    // A pair must see a single periodic image of its partner (an automatic skin needs room
    // for its smallest).
    const bool automatic = params_.skin == 0.0;
    const double range = 2.0 * max_radius_ + (automatic ? SkinBounds::kMin : params_.skin);
    if (params_.channel.length < 2.0 * range)
        throw std::invalid_argument("channel length must be at least twice the largest "
                                    "diameter plus skin");
    if (params_.channel.periodic_y && params_.channel.width < 2.0 * range)
        throw std::invalid_argument("periodic width must be at least twice the largest "
                                    "diameter plus skin");
    list_skin_ = automatic ? std::min(SkinBounds::kInitial, widest_skin()) : params_.skin;

    set_up_base();
    const std::size_t n = p_.size();
    // Every slot of the law's layout (a state's stores are written and read alike), those in
    // use sized to the grains.
    for (int w = 0; w < BoundaryHistory::kSlots; ++w) {
        boundary_history_.slot[w] = ContactHistory(list_.history().layout());
        if (w < slots_) boundary_history_.slot[w].assign_zero(n);
    }
    if (slots_ > BoundaryHistory::kPlanes)
        for (auto& b : boundary_history_.base_grain) b.assign(n, 0);
    boundary_history_.touching.assign(n, 0);
    loads_.resize(params_.threads);
    displacement_parts_.resize(params_.threads);
    rebuild();
    compute_forces();
}

// A pair must see a single periodic image of its partner: the skin stays below this.
double Engine::widest_skin() const {
    double widest = 0.5 * params_.channel.length - 2.0 * max_radius_;
    if (params_.channel.periodic_y)
        widest = std::min(widest, 0.5 * params_.channel.width - 2.0 * max_radius_);
    return widest;
}

void Engine::check_positions() const {
    for (std::size_t i = 0; i < p_.size(); ++i) {
        const bool finite = std::isfinite(p_.x[i]) && std::isfinite(p_.y[i]) &&
                            std::isfinite(p_.z[i]) && std::isfinite(p_.vx[i]) &&
                            std::isfinite(p_.vy[i]) && std::isfinite(p_.vz[i]);
        if (!finite)
            throw SimulationFault("grain " + std::to_string(p_.id[i]) +
                                  " has a non-finite position or velocity: the integration "
                                  "blew up (time step too long for the contacts)");
        for (const PlaneWall& plane : planes_)
            if (plane.distance(p_.x[i], p_.y[i], p_.z[i]) < 0.0)
                throw SimulationFault(
                    describe_grain(p_, i) + " passed through " +
                    (plane.body == Body::base ? "the base" : "a side wall") +
                    ": contacts are under-resolved (too soft, or the time step too long)");
    }
}

void Engine::rebuild() {
    check_positions();
    const std::size_t n = p_.size();
    // An automatic skin follows the list that wore out; one rebuilt because the flow as a
    // whole drifted far (still valid) says nothing about its skin.
    const bool drifted_far =
        !(norm2(mean_displacement_) <= kMaxCommonDisplacement * kMaxCommonDisplacement);
    if (params_.skin > 0.0)
        list_skin_ = params_.skin; // (a continued state's list may have had another)
    else if (rebuilds_ > 0 && !drifted_far)
        list_skin_ =
            next_skin(list_skin_, step_ - built_at_, {std::min(SkinBounds::kMax, widest_skin())});
    for (std::size_t i = 0; i < n; ++i) params_.channel.wrap(p_.x[i], p_.y[i]);
    grid_.bin(p_, params_.channel, 2.0 * max_radius_ + list_skin_);
    const auto& order = grid_.order();
    p_.permute(order);
    GrainVector<double> scratch;
    for (int w = 0; w < slots_; ++w) boundary_history_.slot[w].permute(order, scratch);
    if (slots_ > BoundaryHistory::kPlanes) {
        GrainVector<std::uint32_t> scratch_index;
        for (auto& b : boundary_history_.base_grain) apply_order(b, order, scratch_index);
    }
    GrainVector<std::uint8_t> scratch_bits;
    apply_order(boundary_history_.touching, order, scratch_bits);
    list_.rebuild(p_, grid_, params_.channel, list_skin_, order, params_.threads);
    x0_ = p_.x;
    y0_ = p_.y;
    z0_ = p_.z;
    mean_displacement_ = previous_mean_displacement_ = {}; // displacements now count from here
    balance_threads();
    built_at_ = step_;
    list_unknown_ = false;
    ++rebuilds_;
}

// Splits the rows into one contiguous block per thread, of equal estimated work, and sizes
// each thread's load buffer to the grains its rows can touch. The estimate counts a listed
// pair, a pair in contact (dearer: the contact law) and a grain's own work (walls,
// integration); it depends on the state only, so the split, hence the summation order, is
// reproducible.
void Engine::balance_threads() {
    const std::size_t n = p_.size();
    const int threads = params_.threads;
    constexpr double kGrainCost = 2.0, kPairCost = 1.0, kContactCost = 3.0, kWallCost = 3.0;
    work_.assign(n + 1, 0.0);
    const auto& partners = list_.partners();
    for (std::size_t i = 0; i < n; ++i) {
        const double r = p_.radius[i];
        bool wall = false;
        for (const PlaneWall& plane : planes_)
            wall = wall || plane.distance(p_.x[i], p_.y[i], p_.z[i]) < r;
        double w = kGrainCost + (wall ? kWallCost : 0.0);
        for (std::uint32_t k = list_.row_begin(i); k < list_.row_end(i); ++k) {
            const std::uint32_t j = partners[k];
            double dx = p_.x[i] - p_.x[j], dy = p_.y[i] - p_.y[j];
            const double dz = p_.z[i] - p_.z[j], contact = p_.radius[i] + p_.radius[j];
            params_.channel.minimum_image(dx, dy);
            w += dx * dx + dy * dy + dz * dz < contact * contact ? kContactCost : kPairCost;
        }
        work_[i + 1] = work_[i] + w;
    }
    // Blocks start on a cache-line boundary of every array (they are line-aligned, see
    // GrainVector), so that each thread's vector loops load whole lines: a block starting
    // mid-line made the second thread's kick-drift pass ~1.6x slower (measured), every
    // vector load straddling two lines.
    constexpr std::size_t kGrainsPerLine = detail::kCacheLine / sizeof(double);
    block_.assign(threads + 1, n);
    block_[0] = 0;
    for (int t = 1; t < threads; ++t) {
        const auto split = static_cast<std::size_t>(
            std::lower_bound(work_.begin(), work_.end(), work_[n] * t / threads) - work_.begin());
        block_[t] = split / kGrainsPerLine * kGrainsPerLine;
    }
    size_thread_buffers();
}

void Engine::size_thread_buffers() {
    if (params_.threads == 1) update_reach();
    for (int u = 0; u < params_.threads; ++u) {
        displacement_parts_[u].chunks.resize((block_[u + 1] - block_[u] + kChunk - 1) / kChunk);
        ThreadLoads& l = loads_[u];
        const std::size_t last = std::max(block_[u + 1], row_reach(block_[u], block_[u + 1]));
        l.first = block_[u + 1]; // the interface: grains past the block that its rows reach
        for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz}) a->resize(last - l.first);
    }
    shared_chunks_.clear();
    for (int u = 1; u < params_.threads; ++u)
        for (std::size_t c = block_[u], end = shared_end(u); c < end; c += kChunk)
            shared_chunks_.push_back({u, c});
}

// 1 + the largest partner of rows [first, last) (0 for none).
std::size_t Engine::row_reach(std::size_t first, std::size_t last) const {
    std::size_t reach = 0;
    if (first >= last) return reach;
    const auto& partners = list_.partners();
    for (std::uint32_t k = list_.row_begin(first); k < list_.row_end(last - 1); ++k)
        reach = std::max<std::size_t>(reach, partners[k] + 1);
    return reach;
}

void Engine::advance(std::uint64_t steps, std::span<Observer* const> observers) {
    const auto notify = [&](const BoundaryForces& before) {
        if (observers.empty()) return;
        StepView v = view();
        v.step_boundary_forces = before;
        v.step_boundary_forces += boundary_;
        v.step_boundary_forces = 0.5 * v.step_boundary_forces;
        for (Observer* o : observers) o->on_step(v);
    };
    for (std::uint64_t s = 0; s < steps; ++s) {
        const BoundaryForces before = boundary_;
        // Steps nobody looks at, several to a sweep when they can (see multi_step).
        if (const int fronts = fronts_for(s, steps, observers); fronts > 1) {
            if (const int taken = multi_step(fronts); taken > 0) {
                BoundaryForces previous = before;
                for (int m = 0; m < taken; ++m) {
                    ++step_;
                    boundary_ = fronts_[m].loads.boundary;
                    notify(previous);
                    previous = boundary_;
                }
                s += static_cast<std::uint64_t>(taken) - 1;
                continue;
            }
        }
        // A step ends on whole-step velocities when someone will look at them: the caller
        // after the last step, an observer that reads the grains. Otherwise its second half
        // kick is done with the next step's first and drift inside the contact pass (same
        // operations, same order: bitwise the same trajectory; see step_once).
        bool finish = s + 1 == steps;
        record_contacts_ = false;
        for (Observer* o : observers) {
            record_contacts_ = record_contacts_ || o->reads_contacts(step_ + 1);
            finish = finish || o->reads_grains(step_ + 1) || o->reads_contacts(step_ + 1);
        }
        step_once(finish);
        ++step_;
        if (record_contacts_) contacts_step_ = step_;
        record_contacts_ = false;
        notify(before);
    }
}

// A step: the forces at the drifted positions, then either the second half kick (`finish`:
// the step ends on whole-step velocities) or, fused into the contact pass, the next step's
// kicks and drift chunk by chunk while the chunk's lines are in cache (one sweep over the
// grains per step: the first kick-drift pass of an `advance`, or after a finished step, is
// the only separate one). Either way the same operations in the same order: bitwise the
// same trajectory. A stale list is rebuilt between the drift and the forces.
void Engine::step_once(bool finish) {
    if (!drifted_) {
#pragma omp parallel num_threads(params_.threads)
        kick_drift_pass(omp_get_thread_num());
        combine_displacements();
    }
    if (stale_ || list_unknown_) rebuild();
    const double kick = finish ? 0.5 * params_.dt : 0.0;
#pragma omp parallel num_threads(params_.threads)
    force_pass(omp_get_thread_num(), kick, !finish);
    gather_forces();
    drifted_ = !finish;
    if (!drifted_) return;
    // After the region: a block's shared chunks may have been drifted by another thread.
    for (int t = 0; t < params_.threads; ++t) fold_displacements(t);
    combine_displacements();
}

// Kicks (with kPendingKick, the previous step's second half kick first), drift, loads
// reset and share of the list's validity test of grains [first, last). Two grains cannot
// have come closer by more than |d_i - c| + |d_j - c| for their displacements d since the
// last build and any common vector c; with c the mean displacement (one step old), a flow
// that moves as a whole does not wear the skin out (a multi-step front passes its prediction
// of it, and with kExcursion gets the largest |d - c|^2 back). A NaN also marks the list
// stale (and is reported at the rebuild). Not inlined: both passes run the same code on the same
// chunks, so the displacement sums round alike.
template <bool kPendingKick, bool kExcursion>
[[gnu::noinline]] Engine::DisplacementSum Engine::kick_drift(std::size_t first, std::size_t last,
                                                             Vec3 c) {
    const double dt = params_.dt, half = 0.5 * dt;
    const double limit2 = 0.25 * list_skin_ * list_skin_;
    const Vec3 g = params_.gravity;
    const KickArrays k(p_);
    double* __restrict x = p_.x.data();
    double* __restrict y = p_.y.data();
    double* __restrict z = p_.z.data();
    const double* __restrict x0 = x0_.data();
    const double* __restrict y0 = y0_.data();
    const double* __restrict z0 = z0_.data();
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

// The kick-drift of the chunks of the thread's block that start in [from, to), each sum
// into the chunk's slot.
template <bool kPendingKick>
void Engine::drift_chunks(int thread, std::size_t from, std::size_t to) {
    const std::size_t first = block_[thread], last = block_[thread + 1];
    auto& chunks = displacement_parts_[thread].chunks;
    for (std::size_t c = from; c < to; c += kChunk)
        chunks[(c - first) / kChunk] =
            kick_drift<kPendingKick>(c, std::min(c + kChunk, last), mean_displacement_);
}

void Engine::kick_drift_pass(int thread) {
    drift_chunks<false>(thread, block_[thread], block_[thread + 1]);
    fold_displacements(thread);
}

void Engine::fold_displacements(int thread) {
    DriftPart& d = displacement_parts_[thread];
    d.total = {};
    for (const DisplacementSum& c : d.chunks) fold(d.total, c);
}

void Engine::fold(DisplacementSum& total, const DisplacementSum& chunk) {
    total.sum += chunk.sum;
    total.excursion = std::max(total.excursion, chunk.excursion);
    total.stale = total.stale || chunk.stale;
}

// The grains' mean displacement from their sum (one rounding, wherever it is taken).
Vec3 Engine::mean_displacement(Vec3 sum) const {
    return (1.0 / static_cast<double>(p_.size())) * sum;
}

void Engine::combine_displacements() {
    Vec3 sum{};
    bool stale = false;
    for (const DriftPart& d : displacement_parts_) {
        sum += d.total.sum;
        stale = stale || d.total.stale;
    }
    previous_mean_displacement_ = mean_displacement_;
    mean_displacement_ = mean_displacement(sum);
    stale_ =
        stale || !(norm2(mean_displacement_) <= kMaxCommonDisplacement * kMaxCommonDisplacement);
}

EngineState Engine::state() const {
    EngineState s;
    s.step = step_;
    s.rebuilds = rebuilds_;
    s.list_skin = list_skin_;
    s.built_at = built_at_;
    s.particles = p_;
    s.boundary_history = boundary_history_;
    s.row_start = list_.row_starts();
    s.partner = list_.partners();
    s.pair_history = list_.history();
    s.x0 = x0_;
    s.y0 = y0_;
    s.z0 = z0_;
    s.mean_displacement = mean_displacement_;
    s.boundary = boundary_;
    s.max_overlap = max_overlap_;
    s.block = block_;
    return s;
}

Engine::Engine(const EngineParams& params, EngineState s)
    : params_(params), p_(std::move(s.particles)),
      laws_(make_contact_laws(params.grain_contact, params.boundary_contact, params.dt)),
      list_(history_layout(laws_)), planes_(channel_planes(params.channel)),
      boundary_history_(std::move(s.boundary_history)), x0_(std::move(s.x0)), y0_(std::move(s.y0)),
      z0_(std::move(s.z0)), list_skin_(s.list_skin), built_at_(s.built_at),
      mean_displacement_(s.mean_displacement), boundary_(s.boundary), max_overlap_(s.max_overlap),
      step_(s.step), rebuilds_(s.rebuilds) {
    const std::size_t n = p_.size();
    const auto sized = [n](std::size_t size) { return size == n; };
    bool ok = n > 0 && list_skin_ >= 0.0 && built_at_ <= step_ && s.row_start.size() == n + 1 &&
              sized(x0_.size()) && sized(y0_.size()) && sized(z0_.size()) &&
              sized(boundary_history_.touching.size()) &&
              s.pair_history.layout() == list_.history().layout() &&
              s.partner.size() == s.pair_history.size() && s.row_start.back() == s.partner.size();
    max_radius_ = n > 0 ? *std::max_element(p_.radius.begin(), p_.radius.end()) : 0.0;
    if (!(list_skin_ > 0.0)) {
        // A state that does not say its list's skin (checkpoints before version 5): the
        // list is rebuilt before the first step, so that no test relies on a guessed skin.
        list_skin_ = params_.skin > 0.0 ? params_.skin : SkinBounds::kInitial;
        list_unknown_ = true;
    }
    ok = ok && list_skin_ <= widest_skin();
    set_up_base();
    for (int w = 0; w < BoundaryHistory::kSlots; ++w) {
        const ContactHistory& h = boundary_history_.slot[w];
        ok = ok && h.layout() == list_.history().layout();
        for (int c = 0; c < h.components(); ++c)
            ok = ok && (w < slots_ ? sized(h.values(c).size()) : h.values(c).empty());
    }
    if (slots_ > BoundaryHistory::kPlanes)
        for (const auto& b : boundary_history_.base_grain) {
            ok = ok && sized(b.size());
            for (std::uint32_t g : b) ok = ok && g < params_.base.x.size();
        }
    for (std::uint32_t j : s.partner) ok = ok && j < n;
    if (!ok) throw std::invalid_argument("inconsistent engine state");
    list_.restore(std::move(s.row_start), std::move(s.partner), std::move(s.pair_history));
    loads_.resize(params_.threads);
    displacement_parts_.resize(params_.threads);
    // The row split is kept when the thread count is the same (bitwise-identical
    // continuation); otherwise it is recomputed.
    if (s.block.size() == static_cast<std::size_t>(params_.threads) + 1 && s.block.back() == n) {
        block_ = std::move(s.block);
        size_thread_buffers();
    } else {
        balance_threads();
    }
}

StepView Engine::view() const {
    return {step_,
            time(),
            params_.dt,
            p_,
            params_.gravity,
            boundary_,
            contacts_step_ == step_ ? &contacts_ : nullptr};
}

void Engine::compute_forces() {
#pragma omp parallel num_threads(params_.threads)
    {
        const int t = omp_get_thread_num();
        reset_loads(t);
        force_pass(t, 0.0, false);
    }
    gather_forces();
}

// Gravity on the thread's block (kick_drift does the same).
void Engine::reset_loads(int thread) {
    const KickArrays k(p_);
    for (std::size_t i = block_[thread]; i < block_[thread + 1]; ++i)
        k.reset_loads(i, params_.gravity);
}

// The loads of one thread's rows (its block's own loads start from gravity, see
// reset_loads), then (after a barrier of the enclosing parallel region) its share of the
// chunks earlier threads' rows reach (their interface loads added, then their kick-drift
// with `drift`) and the second half kick of its block's other grains.
void Engine::force_pass(int t, double kick, bool drift) {
    ThreadLoads& l = loads_[t];
    // A thread writes the loads of its own block directly, and those it puts on grains past
    // its block into its interface buffer.
    for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz}) std::fill(a->begin(), a->end(), 0.0);
    l.boundary = {};
    l.max_overlap = 0.0;
    contact_forces(t, drift);
#pragma omp barrier
    // The chunks earlier threads' rows reach are complete only now: each thread finishes an
    // equal share of them, whichever block they are in (the operations on a grain are the
    // same whoever does them; left to their owner, they kept the others waiting: measured
    // 0.2 s of 3 s on the second of two threads).
    const std::size_t shared = shared_chunks_.size();
    const auto threads = static_cast<std::size_t>(params_.threads);
    const auto share = static_cast<std::size_t>(t);
    for (std::size_t s = shared * share / threads; s < shared * (share + 1) / threads; ++s)
        finish_shared_chunk(shared_chunks_[s], kick, drift);
    if (kick == 0.0) return; // no second half kick (see step_once)
    kick_grains(shared_end(t), block_[t + 1], kick);
}

// What earlier threads' rows put on the chunk (always in thread order: bitwise
// reproducible), then its kick-drift (`drift`) or its second half kick.
void Engine::finish_shared_chunk(SharedChunk chunk, double kick, bool drift) {
    const std::size_t first = chunk.first,
                      last = std::min(first + kChunk, block_[chunk.thread + 1]);
    for (int u = 0; u < chunk.thread; ++u) {
        const ThreadLoads& o = loads_[u];
        const std::size_t begin = std::max(first, o.first);
        const std::size_t end = std::min(last, o.first + o.fx.size());
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t q = i - o.first;
            p_.fx[i] += o.fx[q];
            p_.fy[i] += o.fy[q];
            p_.fz[i] += o.fz[q];
            p_.tx[i] += o.tx[q];
            p_.ty[i] += o.ty[q];
            p_.tz[i] += o.tz[q];
        }
    }
    if (drift) drift_chunks<true>(chunk.thread, first, last);
    if (kick != 0.0) kick_grains(first, last, kick);
}

void Engine::kick_grains(std::size_t first, std::size_t last, double kick) {
    const KickArrays k(p_);
#pragma omp simd
    for (std::size_t i = first; i < last; ++i) k.kick(i, kick);
}

void Engine::gather_forces() {
    boundary_ = {};
    max_overlap_ = 0.0;
    for (const ThreadLoads& l : loads_) {
        boundary_ += l.boundary;
        max_overlap_ = std::max(max_overlap_, l.max_overlap);
    }
    if (record_contacts_) {
        contacts_.clear();
        for (ThreadLoads& l : loads_) {
            contacts_.insert(contacts_.end(), l.contacts.begin(), l.contacts.end());
            l.contacts.clear();
        }
    }
    check_overlap(max_overlap_, step_);
}

void Engine::check_overlap(double max_overlap, std::uint64_t step) const {
    if (max_overlap > params_.overlap_limit) {
        std::ostringstream s;
        s << "an overlap reached " << max_overlap
          << " of a grain diameter at t = " << static_cast<double>(step) * params_.dt << " (bound "
          << params_.overlap_limit
          << "): contacts are too soft for these impacts, or the time step too long";
        throw SimulationFault(s.str());
    }
}

// The first grain of the thread's block that no earlier thread's rows reach.
std::size_t Engine::unshared_begin(int thread) const {
    std::size_t end = block_[thread];
    for (int u = 0; u < thread; ++u) end = std::max(end, loads_[u].first + loads_[u].fx.size());
    return std::min(end, block_[thread + 1]);
}

// The start of the thread's first chunk that no earlier thread's rows reach (chunks count
// from the block's start).
std::size_t Engine::shared_end(int thread) const {
    const std::size_t first = block_[thread];
    const std::size_t chunks = (unshared_begin(thread) - first + kChunk - 1) / kChunk;
    return std::min(first + chunks * kChunk, block_[thread + 1]);
}

// Grain-grain contacts row by row, each row followed by its grain's wall contacts: the
// grain's loads are complete for this thread once its row is done (a half list: later rows
// never reach it), so the walls add theirs in the same order as a separate pass would, while
// the grain's data are in cache. Each chunk of rows is followed, with `drift`, by its grains'
// kick-drift once no row left reads or loads them: rows only reach later grains, so after the
// chunk's rows its grains' loads are complete, unless an earlier thread's rows reach them (those
// wait for the barrier, see force_pass).
void Engine::contact_forces(int thread, bool drift) {
    ThreadLoads& l = loads_[thread];
    const std::size_t end = block_[thread + 1];
    const std::size_t first_unshared = shared_end(thread);
    for (std::size_t c = block_[thread]; c < end; c += kChunk) {
        const std::size_t c_end = std::min(c + kChunk, end);
        contact_rows(c, c_end, end, l);
        if (drift && c >= first_unshared) drift_chunks<true>(thread, c, c_end);
    }
}

// Rows [first, last) (then each grain's wall contacts): the loads on grains below `end`
// go to the particles, those past it to `l`'s interface. The run's law is looked up here,
// once per chunk of rows; the loops below are compiled for each law.
void Engine::contact_rows(std::size_t first, std::size_t last, std::size_t end, ThreadLoads& l) {
    std::visit([&](const auto& laws) { contact_rows(laws, first, last, end, l); }, laws_);
}

template <class Law>
void Engine::contact_rows(const LawPair<Law>& laws, std::size_t first, std::size_t last,
                          std::size_t end, ThreadLoads& l) {
    ContactBatch& batch = l.batch;
    gather_contacts<Law>(first, last, batch);
    l.max_overlap = std::max(l.max_overlap, batch.evaluate(laws.grain));
    add_contact_loads(laws.boundary, first, last, end, l);
}

// Pass 1 of the rows [first, last): the touching pairs' states into the batch (row by row,
// in list order), the open pairs' histories forgotten.
template <class Law>
void Engine::gather_contacts(std::size_t first, std::size_t last, ContactBatch& batch) {
    // Local restrict pointers: the stores below cannot alias the arrays' own pointers, so the
    // compiler need not reload them for every pair.
    const double* __restrict x = p_.x.data();
    const double* __restrict y = p_.y.data();
    const double* __restrict z = p_.z.data();
    const double* __restrict vx = p_.vx.data();
    const double* __restrict vy = p_.vy.data();
    const double* __restrict vz = p_.vz.data();
    const double* __restrict wx = p_.wx.data();
    const double* __restrict wy = p_.wy.data();
    const double* __restrict wz = p_.wz.data();
    const double* __restrict radius = p_.radius.data();
    const double* __restrict mass = p_.mass.data();
    const std::uint32_t* __restrict partner = list_.partners().data();
    const std::uint32_t* __restrict row_start = list_.row_starts().data();
    constexpr int kHistory = Law::kHistory;
    std::array<double* __restrict, kHistory> history;
    for (int h = 0; h < kHistory; ++h) history[h] = list_.history().component(h);
    const Channel ch = params_.channel;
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
void Engine::add_contact_loads(const Law& boundary_law, std::size_t first, std::size_t last,
                               std::size_t end, ThreadLoads& l) {
    const ContactBatch& batch = l.batch;
    using B = ContactBatch;
    const double* __restrict radius = p_.radius.data();
    constexpr int kHistory = Law::kHistory;
    std::array<double* __restrict, kHistory> history;
    for (int h = 0; h < kHistory; ++h) history[h] = list_.history().component(h);
    constexpr int kRolling = B::Layout<Law>::kRollingField;
    // Loads on the block's own grains, and on the interface past it (index grain - end).
    double* __restrict fx = p_.fx.data();
    double* __restrict fy = p_.fy.data();
    double* __restrict fz = p_.fz.data();
    double* __restrict tx = p_.tx.data();
    double* __restrict ty = p_.ty.data();
    double* __restrict tz = p_.tz.data();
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
    const bool record = record_contacts_;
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
        const bool boundaries = near_boundaries(i);
        if (!touched && !boundaries) continue; // the grain's loads stay as they are
        Vec3 force{fx[i], fy[i], fz[i]}, torque{tx[i], ty[i], tz[i]};
        if (touched) {
            force += fi;
            torque += ti;
        }
        if (boundaries) boundary_contacts(boundary_law, i, l, force, torque, max_overlap);
        fx[i] = force.x;
        fy[i] = force.y;
        fz[i] = force.z;
        tx[i] = torque.x;
        ty[i] = torque.y;
        tz[i] = torque.z;
    }
    l.max_overlap = std::max(l.max_overlap, max_overlap);
}

// Contact i's history in a store, as law Law's (the store has its layout), and back.
template <class Law>
inline LawHistory<Law> load_history(const ContactHistory& store, std::size_t i) {
    LawHistory<Law> h;
    for (int c = 0; c < Law::kHistory; ++c) h[c] = store.values(c)[i];
    return h;
}
template <class Law>
inline void store_history(const LawHistory<Law>& h, ContactHistory& store, std::size_t i) {
    for (int c = 0; c < Law::kHistory; ++c) store.values(c)[i] = h[c];
}

// Whether grain i may touch a boundary (a plane or a glued base grain), or still holds the
// history of such a contact.
inline bool Engine::near_boundaries(std::size_t i) const {
    return boundary_history_.touching[i] != 0 ||
           !planes_.clear_of_all(p_.y[i], p_.z[i], p_.radius[i], base_top_);
}

// The glued grains' lookup and the wall slots they need (nothing for a flat base).
void Engine::set_up_base() {
    const BaseGrains& base = params_.base;
    if (base.empty()) return;
    if (!(base.radius > 0.0) || base.x.size() != base.y.size() || base.x.size() >= UINT32_MAX)
        throw std::invalid_argument("inconsistent bumpy base");
    slots_ = BoundaryHistory::kSlots;
    base_top_ = 2.0 * base.radius;
    base_lookup_ = BaseLookup(params_.channel, base, max_radius_ + base.radius);
}

// Grain i's contacts with the boundaries (the planes in slot order, then the glued grains),
// added to its loads.
template <class Law>
inline void Engine::boundary_contacts(const Law& law, std::size_t i, ThreadLoads& l, Vec3& force,
                                      Vec3& torque, double& max_overlap) {
    const Particles& p = p_;
    const double r = p.radius[i];
    std::uint8_t& touching = boundary_history_.touching[i];
    for (std::size_t w = 0; w < planes_.count; ++w) { // the plane's history slot: w
        const PlaneWall& plane = planes_.plane[w];
        const double distance = plane.distance(p.x[i], p.y[i], p.z[i]);
        const std::uint8_t bit = static_cast<std::uint8_t>(1u << w);
        ContactHistory& store = boundary_history_.slot[w];
        if (distance >= r) {
            if (touching & bit) {
                store.clear(i); // contact open: history forgotten
                touching &= static_cast<std::uint8_t>(~bit);
            }
            continue;
        }
        LawHistory<Law> history = load_history<Law>(store, i);
        const ContactLoad c =
            plane_load(law, plane.normal, distance, r, {p.vx[i], p.vy[i], p.vz[i]},
                       {p.wx[i], p.wy[i], p.wz[i]}, p.mass[i], history);
        store_history<Law>(history, store, i);
        touching |= bit;
        force += c.force;
        torque += r * c.torque_per_radius;
        if constexpr (Law::kRolling) torque += c.rolling_torque;
        l.boundary.on(plane.body) += -c.force;
        if (record_contacts_) // to the contact point on the wall's plane
            l.contacts.push_back({static_cast<std::uint32_t>(i), ContactForce::of(plane.body),
                                  c.force, -distance * plane.normal});
        max_overlap = std::max(max_overlap, (r - distance) / (2.0 * r));
    }
    if (slots_ > BoundaryHistory::kPlanes)
        base_grain_contacts(law, i, l, force, torque, max_overlap);
}

// Grain i's contacts with the glued base grains: those its slots hold first (in slot order;
// a slot whose contact opened is freed), then the new ones the lookup finds, each into a free
// slot. A contact beyond kBaseSlots at once (never seen with glued grains of the grains'
// size) is computed without a history. The forces on the glued grains are the base force.
template <class Law>
void Engine::base_grain_contacts(const Law& law, std::size_t i, ThreadLoads& l, Vec3& force,
                                 Vec3& torque, double& max_overlap) {
    const Particles& p = p_;
    const BaseGrains& base = params_.base;
    const double r = p.radius[i], rb = base.radius, reach = r + rb;
    const Vec3 v{p.vx[i], p.vy[i], p.vz[i]}, w{p.wx[i], p.wy[i], p.wz[i]};
    std::uint8_t& touching = boundary_history_.touching[i];
    // The contact with glued grain b, history in slot s (or none): false if it is open.
    const auto contact = [&](std::uint32_t b, int s) {
        const Vec3 sep = glued_separation(params_.channel, base, b, p.x[i], p.y[i], p.z[i]);
        const double d2 = norm2(sep);
        if (d2 >= reach * reach) return false;
        const double d = std::sqrt(d2);
        LawHistory<Law> history{};
        ContactHistory* store =
            s >= 0 ? &boundary_history_.slot[BoundaryHistory::kPlanes + s] : nullptr;
        if (store) history = load_history<Law>(*store, i);
        const ContactLoad c = glued_sphere_load(law, sep, d, r, rb, v, w, p.mass[i], history);
        if (store) store_history<Law>(history, *store, i);
        force += c.force;
        torque += r * c.torque_per_radius;
        if constexpr (Law::kRolling) torque += c.rolling_torque;
        l.boundary.base += -c.force;
        if (record_contacts_) // to the contact point on the glued grain's surface
            l.contacts.push_back({static_cast<std::uint32_t>(i), ContactForce::kBase, c.force,
                                  -((d - rb) / d) * sep});
        max_overlap = std::max(max_overlap, (reach - d) / (2.0 * std::min(r, rb)));
        return true;
    };
    const auto bit = [](int s) {
        return static_cast<std::uint8_t>(1u << (BoundaryHistory::kPlanes + s));
    };
    for (int s = 0; s < BoundaryHistory::kBaseSlots; ++s) {
        if (!(touching & bit(s))) continue;
        if (!contact(boundary_history_.base_grain[s][i], s)) {
            boundary_history_.slot[BoundaryHistory::kPlanes + s].clear(i);
            touching &= static_cast<std::uint8_t>(~bit(s));
        }
    }
    if (p.z[i] >= r + base_top_) return;
    base_lookup_.for_each_candidate(p.x[i], p.y[i], [&](std::uint32_t b) {
        int free = -1;
        for (int s = 0; s < BoundaryHistory::kBaseSlots; ++s) {
            if (!(touching & bit(s))) {
                if (free < 0) free = s;
            } else if (boundary_history_.base_grain[s][i] == b) {
                return; // already done, from its slot
            }
        }
        if (contact(b, free) && free >= 0) {
            boundary_history_.base_grain[free][i] = b;
            touching |= bit(free);
        }
    });
}

std::vector<std::uint32_t> Engine::contact_counts() const {
    std::vector<std::uint32_t> count(p_.size(), 0);
    // Every touching pair is in the list: it holds all pairs within the skin.
    for (std::size_t i = 0; i < p_.size(); ++i)
        for (std::uint32_t k = list_.row_begin(i); k < list_.row_end(i); ++k) {
            const std::uint32_t j = list_.partner(k);
            double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
            const double dz = p_.z[j] - p_.z[i];
            params_.channel.minimum_image(dx, dy);
            const double reach = p_.radius[i] + p_.radius[j];
            if (dx * dx + dy * dy + dz * dz < reach * reach) {
                ++count[i];
                ++count[j];
            }
        }
    return count;
}

// Used by the multi-step sweep (engine_multi_step.cpp).
template Engine::DisplacementSum Engine::kick_drift<true, true>(std::size_t, std::size_t, Vec3);

} // namespace chuteflow::core
