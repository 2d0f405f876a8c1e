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

// The largest grain's radius (0 for none).
double largest_radius(const Particles& p) {
    return p.size() > 0 ? *std::max_element(p.radius.begin(), p.radius.end()) : 0.0;
}

} // namespace

Engine::Engine(const EngineParams& params, Particles initial)
    : params_(params), interactions_(params, largest_radius(initial)),
      integrator_(params.dt, params.gravity) {
    state_.particles = std::move(initial);
    state_.list = PairList(history_layout(interactions_.laws()));
    if (params_.threads < 1) throw std::invalid_argument("threads must be at least 1");
    if (!(params_.dt > 0.0)) throw std::invalid_argument("dt must be positive");
    if (!(params_.skin >= 0.0))
        throw std::invalid_argument("skin must be positive (or 0: automatic)");
    if (state_.particles.size() == 0) throw std::invalid_argument("no grains");
    if (state_.particles.size() >= UINT32_MAX) throw std::invalid_argument("too many grains");
    max_radius_ = largest_radius(state_.particles);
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
    state_.list_skin = automatic ? std::min(SkinBounds::kInitial, widest_skin()) : params_.skin;

    state_.boundary_history.reset(state_.particles.size(), interactions_.boundaries().slots(),
                                  state_.list.history().layout());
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
    for (std::size_t i = 0; i < state_.particles.size(); ++i) {
        const bool finite =
            std::isfinite(state_.particles.x[i]) && std::isfinite(state_.particles.y[i]) &&
            std::isfinite(state_.particles.z[i]) && std::isfinite(state_.particles.vx[i]) &&
            std::isfinite(state_.particles.vy[i]) && std::isfinite(state_.particles.vz[i]);
        if (!finite)
            throw SimulationFault("grain " + std::to_string(state_.particles.id[i]) +
                                  " has a non-finite position or velocity: the integration "
                                  "blew up (time step too long for the contacts)");
        for (const PlaneWall& plane : interactions_.boundaries().planes)
            if (plane.distance(state_.particles.x[i], state_.particles.y[i],
                               state_.particles.z[i]) < 0.0)
                throw SimulationFault(
                    describe_grain(state_.particles, i) + " passed through " +
                    (plane.body == Body::base ? "the base" : "a side wall") +
                    ": contacts are under-resolved (too soft, or the time step too long)");
    }
}

void Engine::rebuild() {
    check_positions();
    const std::size_t n = state_.particles.size();
    // An automatic skin follows the list that wore out; one rebuilt because the flow as a
    // whole drifted far (still valid) says nothing about its skin.
    const bool drifted_far =
        !(norm2(state_.mean_displacement) <= kMaxCommonDisplacement * kMaxCommonDisplacement);
    if (params_.skin > 0.0)
        state_.list_skin = params_.skin; // (a continued state's list may have had another)
    else if (state_.rebuilds > 0 && !drifted_far)
        state_.list_skin = next_skin(state_.list_skin, state_.step - state_.built_at,
                                     {std::min(SkinBounds::kMax, widest_skin())});
    for (std::size_t i = 0; i < n; ++i)
        params_.channel.wrap(state_.particles.x[i], state_.particles.y[i]);
    grid_.bin(state_.particles, params_.channel, 2.0 * max_radius_ + state_.list_skin);
    const auto& order = grid_.order();
    state_.particles.permute(order);
    state_.boundary_history.permute(order, interactions_.boundaries().slots());
    list_builder_.rebuild(state_.list, state_.particles, grid_, params_.channel, state_.list_skin,
                          order, params_.threads);
    state_.x0 = state_.particles.x;
    state_.y0 = state_.particles.y;
    state_.z0 = state_.particles.z;
    state_.mean_displacement =
        previous_mean_displacement_ = {}; // displacements now count from here
    balance_threads();
    state_.built_at = state_.step;
    list_unknown_ = false;
    ++state_.rebuilds;
}

// Splits the rows into one contiguous block per thread, of equal estimated work, and sizes
// each thread's load buffer to the grains its rows can touch. The estimate counts a listed
// pair, a pair in contact (dearer: the contact law) and a grain's own work (walls,
// integration); it depends on the state only, so the split, hence the summation order, is
// reproducible.
void Engine::balance_threads() {
    const std::size_t n = state_.particles.size();
    const int threads = params_.threads;
    constexpr double kGrainCost = 2.0, kPairCost = 1.0, kContactCost = 3.0, kWallCost = 3.0;
    work_.assign(n + 1, 0.0);
    const auto& partners = state_.list.partners();
    for (std::size_t i = 0; i < n; ++i) {
        const double r = state_.particles.radius[i];
        bool wall = false;
        for (const PlaneWall& plane : interactions_.boundaries().planes)
            wall = wall || plane.distance(state_.particles.x[i], state_.particles.y[i],
                                          state_.particles.z[i]) < r;
        double w = kGrainCost + (wall ? kWallCost : 0.0);
        for (std::uint32_t k = state_.list.row_begin(i); k < state_.list.row_end(i); ++k) {
            const std::uint32_t j = partners[k];
            double dx = state_.particles.x[i] - state_.particles.x[j],
                   dy = state_.particles.y[i] - state_.particles.y[j];
            const double dz = state_.particles.z[i] - state_.particles.z[j],
                         contact = state_.particles.radius[i] + state_.particles.radius[j];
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
    state_.block.assign(threads + 1, n);
    state_.block[0] = 0;
    for (int t = 1; t < threads; ++t) {
        const auto split = static_cast<std::size_t>(
            std::lower_bound(work_.begin(), work_.end(), work_[n] * t / threads) - work_.begin());
        state_.block[t] = split / kGrainsPerLine * kGrainsPerLine;
    }
    size_thread_buffers();
}

void Engine::size_thread_buffers() {
    if (params_.threads == 1) update_reach();
    for (int u = 0; u < params_.threads; ++u) {
        displacement_parts_[u].chunks.resize((state_.block[u + 1] - state_.block[u] + kChunk - 1) /
                                             kChunk);
        ThreadLoads& l = loads_[u];
        const std::size_t last =
            std::max(state_.block[u + 1], row_reach(state_.block[u], state_.block[u + 1]));
        l.first = state_.block[u + 1]; // the interface: grains past the block that its rows reach
        for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz}) a->resize(last - l.first);
    }
    shared_chunks_.clear();
    for (int u = 1; u < params_.threads; ++u)
        for (std::size_t c = state_.block[u], end = shared_end(u); c < end; c += kChunk)
            shared_chunks_.push_back({u, c});
}

// 1 + the largest partner of rows [first, last) (0 for none).
std::size_t Engine::row_reach(std::size_t first, std::size_t last) const {
    std::size_t reach = 0;
    if (first >= last) return reach;
    const auto& partners = state_.list.partners();
    for (std::uint32_t k = state_.list.row_begin(first); k < state_.list.row_end(last - 1); ++k)
        reach = std::max<std::size_t>(reach, partners[k] + 1);
    return reach;
}

void Engine::advance(std::uint64_t steps, std::span<Observer* const> observers) {
    const auto notify = [&](const BoundaryForces& before) {
        if (observers.empty()) return;
        StepView v = view();
        v.step_boundary_forces = before;
        v.step_boundary_forces += state_.boundary;
        v.step_boundary_forces = 0.5 * v.step_boundary_forces;
        for (Observer* o : observers) o->on_step(v);
    };
    for (std::uint64_t s = 0; s < steps; ++s) {
        const BoundaryForces before = state_.boundary;
        // Steps nobody looks at, several to a sweep when they can (see multi_step).
        if (const int fronts = fronts_for(s, steps, observers); fronts > 1) {
            if (const int taken = multi_step(fronts); taken > 0) {
                BoundaryForces previous = before;
                for (int m = 0; m < taken; ++m) {
                    ++state_.step;
                    state_.boundary = fronts_[m].loads.boundary;
                    notify(previous);
                    previous = state_.boundary;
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
            record_contacts_ = record_contacts_ || o->reads_contacts(state_.step + 1);
            finish =
                finish || o->reads_grains(state_.step + 1) || o->reads_contacts(state_.step + 1);
        }
        step_once(finish);
        ++state_.step;
        if (record_contacts_) contacts_step_ = state_.step;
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

// The kick-drift of the chunks of the thread's block that start in [from, to), each sum
// into the chunk's slot.
template <bool kPendingKick>
void Engine::drift_chunks(int thread, std::size_t from, std::size_t to) {
    const std::size_t first = state_.block[thread], last = state_.block[thread + 1];
    auto& chunks = displacement_parts_[thread].chunks;
    for (std::size_t c = from; c < to; c += kChunk)
        chunks[(c - first) / kChunk] = integrator_.kick_drift<kPendingKick>(
            state_, c, std::min(c + kChunk, last), state_.mean_displacement);
}

void Engine::kick_drift_pass(int thread) {
    drift_chunks<false>(thread, state_.block[thread], state_.block[thread + 1]);
    fold_displacements(thread);
}

void Engine::fold_displacements(int thread) {
    DriftPart& d = displacement_parts_[thread];
    d.total = {};
    for (const DisplacementSum& c : d.chunks) fold(d.total, c);
}

// The grains' mean displacement from their sum (one rounding, wherever it is taken).
Vec3 Engine::mean_displacement(Vec3 sum) const {
    return (1.0 / static_cast<double>(state_.particles.size())) * sum;
}

void Engine::combine_displacements() {
    Vec3 sum{};
    bool stale = false;
    for (const DriftPart& d : displacement_parts_) {
        sum += d.total.sum;
        stale = stale || d.total.stale;
    }
    previous_mean_displacement_ = state_.mean_displacement;
    state_.mean_displacement = mean_displacement(sum);
    stale_ = stale ||
             !(norm2(state_.mean_displacement) <= kMaxCommonDisplacement * kMaxCommonDisplacement);
}

EngineState Engine::state() const {
    return state_;
}

Engine::Engine(const EngineParams& params, EngineState s)
    : params_(params), state_(std::move(s)),
      interactions_(params, largest_radius(state_.particles)),
      integrator_(params.dt, params.gravity) {
    EngineState& e = state_;
    const std::size_t n = e.particles.size();
    const auto sized = [n](std::size_t size) { return size == n; };
    const HistoryLayout layout = history_layout(interactions_.laws());
    bool ok = n > 0 && e.list_skin >= 0.0 && e.built_at <= e.step && sized(e.x0.size()) &&
              sized(e.y0.size()) && sized(e.z0.size()) && e.list.fits(n, layout);
    max_radius_ = largest_radius(e.particles);
    if (!(e.list_skin > 0.0)) {
        // A state that does not say its list's skin (checkpoints before version 5): the
        // list is rebuilt before the first step, so that no test relies on a guessed skin.
        e.list_skin = params_.skin > 0.0 ? params_.skin : SkinBounds::kInitial;
        list_unknown_ = true;
    }
    ok = ok && e.list_skin <= widest_skin();
    ok = ok && e.boundary_history.fits(n, interactions_.boundaries().slots(), layout,
                                       params_.base.x.size());
    if (!ok) throw std::invalid_argument("inconsistent engine state");
    loads_.resize(params_.threads);
    displacement_parts_.resize(params_.threads);
    // The row split is kept when the thread count is the same (bitwise-identical
    // continuation); otherwise it is recomputed.
    if (e.block.size() == static_cast<std::size_t>(params_.threads) + 1 && e.block.back() == n)
        size_thread_buffers();
    else
        balance_threads();
}

StepView Engine::view() const {
    return {state_.step,
            time(),
            params_.dt,
            state_.particles,
            params_.gravity,
            state_.boundary,
            contacts_step_ == state_.step ? &contacts_ : nullptr};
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
    integrator_.reset_loads(state_.particles, state_.block[thread], state_.block[thread + 1]);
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
    integrator_.kick(state_.particles, shared_end(t), state_.block[t + 1], kick);
}

// What earlier threads' rows put on the chunk (always in thread order: bitwise
// reproducible), then its kick-drift (`drift`) or its second half kick.
void Engine::finish_shared_chunk(SharedChunk chunk, double kick, bool drift) {
    const std::size_t first = chunk.first,
                      last = std::min(first + kChunk, state_.block[chunk.thread + 1]);
    for (int u = 0; u < chunk.thread; ++u) {
        const ThreadLoads& o = loads_[u];
        const std::size_t begin = std::max(first, o.first);
        const std::size_t end = std::min(last, o.first + o.fx.size());
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t q = i - o.first;
            state_.particles.fx[i] += o.fx[q];
            state_.particles.fy[i] += o.fy[q];
            state_.particles.fz[i] += o.fz[q];
            state_.particles.tx[i] += o.tx[q];
            state_.particles.ty[i] += o.ty[q];
            state_.particles.tz[i] += o.tz[q];
        }
    }
    if (drift) drift_chunks<true>(chunk.thread, first, last);
    if (kick != 0.0) integrator_.kick(state_.particles, first, last, kick);
}

void Engine::gather_forces() {
    state_.boundary = {};
    state_.max_overlap = 0.0;
    for (const ThreadLoads& l : loads_) {
        state_.boundary += l.boundary;
        state_.max_overlap = std::max(state_.max_overlap, l.max_overlap);
    }
    if (record_contacts_) {
        contacts_.clear();
        for (ThreadLoads& l : loads_) {
            contacts_.insert(contacts_.end(), l.contacts.begin(), l.contacts.end());
            l.contacts.clear();
        }
    }
    check_overlap(state_.max_overlap, state_.step);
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
    std::size_t end = state_.block[thread];
    for (int u = 0; u < thread; ++u) end = std::max(end, loads_[u].first + loads_[u].fx.size());
    return std::min(end, state_.block[thread + 1]);
}

// The start of the thread's first chunk that no earlier thread's rows reach (chunks count
// from the block's start).
std::size_t Engine::shared_end(int thread) const {
    const std::size_t first = state_.block[thread];
    const std::size_t chunks = (unshared_begin(thread) - first + kChunk - 1) / kChunk;
    return std::min(first + chunks * kChunk, state_.block[thread + 1]);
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
    const std::size_t end = state_.block[thread + 1];
    const std::size_t first_unshared = shared_end(thread);
    for (std::size_t c = state_.block[thread]; c < end; c += kChunk) {
        const std::size_t c_end = std::min(c + kChunk, end);
        interactions_.rows(state_, c, c_end, end, l, record_contacts_);
        if (drift && c >= first_unshared) drift_chunks<true>(thread, c, c_end);
    }
}

std::vector<std::uint32_t> Engine::contact_counts() const {
    std::vector<std::uint32_t> count(state_.particles.size(), 0);
    // Every touching pair is in the list: it holds all pairs within the skin.
    for (std::size_t i = 0; i < state_.particles.size(); ++i)
        for (std::uint32_t k = state_.list.row_begin(i); k < state_.list.row_end(i); ++k) {
            const std::uint32_t j = state_.list.partner(k);
            double dx = state_.particles.x[j] - state_.particles.x[i],
                   dy = state_.particles.y[j] - state_.particles.y[i];
            const double dz = state_.particles.z[j] - state_.particles.z[i];
            params_.channel.minimum_image(dx, dy);
            const double reach = state_.particles.radius[i] + state_.particles.radius[j];
            if (dx * dx + dy * dy + dz * dz < reach * reach) {
                ++count[i];
                ++count[j];
            }
        }
    return count;
}

} // namespace chuteflow::core
