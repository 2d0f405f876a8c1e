#include "core/single_step_schedule.hpp"

#include <omp.h>

#include <algorithm>

namespace chuteflow::core {

void SingleStepSchedule::prepare(const EngineState& s) {
    const auto& block = s.block;
    for (int u = 0; u < threads_; ++u) {
        parts_[u].chunks.resize((block[u + 1] - block[u] + kChunk - 1) / kChunk);
        ThreadLoads& l = loads_[u];
        const std::size_t last = std::max(block[u + 1], s.list.reach(block[u], block[u + 1]));
        l.first = block[u + 1]; // the interface: grains past the block that its rows reach
        for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz}) a->resize(last - l.first);
    }
    shared_chunks_.clear();
    for (int u = 1; u < threads_; ++u)
        for (std::size_t c = block[u], end = shared_end(s, u); c < end; c += kChunk)
            shared_chunks_.push_back({u, c});
}

void SingleStepSchedule::kick_drift(EngineState& s, const VerletIntegrator& integrator) {
#pragma omp parallel num_threads(threads_)
    {
        const int t = omp_get_thread_num();
        drift_chunks<false>(t, s, integrator, s.block[t], s.block[t + 1]);
        fold_displacements(t);
    }
}

void SingleStepSchedule::forces(EngineState& s, const ContactPass& interactions,
                                const VerletIntegrator& integrator, double kick, bool drift,
                                bool record, bool from_weights) {
#pragma omp parallel num_threads(threads_)
    {
        const int t = omp_get_thread_num();
        if (from_weights) integrator.reset_loads(s.particles, s.block[t], s.block[t + 1]);
        force_pass(t, s, interactions, integrator, kick, drift, record);
    }
    if (!drift) return;
    // After the region: a block's shared chunks may have been drifted by another thread.
    for (int t = 0; t < threads_; ++t) fold_displacements(t);
}

DisplacementSum SingleStepSchedule::displacements() const {
    DisplacementSum total;
    for (const DriftPart& d : parts_) {
        total.sum += d.total.sum;
        total.stale = total.stale || d.total.stale;
    }
    return total;
}

void SingleStepSchedule::gather(BoundaryForces& boundary, double& max_overlap,
                                std::vector<ContactForce>* contacts) {
    boundary = {};
    max_overlap = 0.0;
    for (const ThreadLoads& l : loads_) {
        boundary += l.boundary;
        max_overlap = std::max(max_overlap, l.max_overlap);
    }
    if (!contacts) return;
    contacts->clear();
    for (ThreadLoads& l : loads_) {
        contacts->insert(contacts->end(), l.contacts.begin(), l.contacts.end());
        l.contacts.clear();
    }
}

// The loads of one thread's rows (its block's own loads start from the weights: the last
// drift, or `forces`, reset them), then (after a barrier of the enclosing parallel region)
// its share of the chunks earlier threads' rows reach (their interface loads added, then
// their kick-drift with `drift`) and the second half kick of its block's other grains.
void SingleStepSchedule::force_pass(int t, EngineState& s, const ContactPass& interactions,
                                    const VerletIntegrator& integrator, double kick, bool drift,
                                    bool record) {
    ThreadLoads& l = loads_[t];
    // A thread writes the loads of its own block directly, and those it puts on grains past
    // its block into its interface buffer.
    for (auto* a : {&l.fx, &l.fy, &l.fz, &l.tx, &l.ty, &l.tz}) std::fill(a->begin(), a->end(), 0.0);
    l.boundary = {};
    l.max_overlap = 0.0;
    contact_rows(t, s, interactions, integrator, drift, record);
#pragma omp barrier
    // The chunks earlier threads' rows reach are complete only now: each thread finishes an
    // equal share of them, whichever block they are in (the operations on a grain are the
    // same whoever does them; left to their owner, they kept the others waiting: measured
    // 0.2 s of 3 s on the second of two threads).
    const std::size_t shared = shared_chunks_.size();
    const auto threads = static_cast<std::size_t>(threads_);
    const auto share = static_cast<std::size_t>(t);
    for (std::size_t c = shared * share / threads; c < shared * (share + 1) / threads; ++c)
        finish_shared_chunk(shared_chunks_[c], s, integrator, kick, drift);
    if (kick == 0.0) return; // no second half kick (the fused step does it in the drift)
    integrator.kick(s.particles, shared_end(s, t), s.block[t + 1], kick);
}

// The thread's rows chunk by chunk, each chunk followed, with `drift`, by its grains'
// kick-drift once no row left reads or loads them: rows only reach later grains, so after
// the chunk's rows its grains' loads are complete, unless an earlier thread's rows reach
// them (those wait for the barrier, see force_pass).
void SingleStepSchedule::contact_rows(int t, EngineState& s, const ContactPass& interactions,
                                      const VerletIntegrator& integrator, bool drift, bool record) {
    ThreadLoads& l = loads_[t];
    const std::size_t end = s.block[t + 1];
    const std::size_t first_unshared = shared_end(s, t);
    for (std::size_t c = s.block[t]; c < end; c += kChunk) {
        const std::size_t c_end = std::min(c + kChunk, end);
        interactions.rows(s, c, c_end, end, l, record);
        if (drift && c >= first_unshared) drift_chunks<true>(t, s, integrator, c, c_end);
    }
}

// What earlier threads' rows put on the chunk (always in thread order: bitwise
// reproducible), then its kick-drift (`drift`) or its second half kick.
void SingleStepSchedule::finish_shared_chunk(SharedChunk chunk, EngineState& s,
                                             const VerletIntegrator& integrator, double kick,
                                             bool drift) {
    Particles& p = s.particles;
    const std::size_t first = chunk.first,
                      last = std::min(first + kChunk, s.block[chunk.thread + 1]);
    for (int u = 0; u < chunk.thread; ++u) {
        const ThreadLoads& o = loads_[u];
        const std::size_t begin = std::max(first, o.first);
        const std::size_t end = std::min(last, o.first + o.fx.size());
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t q = i - o.first;
            p.fx[i] += o.fx[q];
            p.fy[i] += o.fy[q];
            p.fz[i] += o.fz[q];
            p.tx[i] += o.tx[q];
            p.ty[i] += o.ty[q];
            p.tz[i] += o.tz[q];
        }
    }
    if (drift) drift_chunks<true>(chunk.thread, s, integrator, first, last);
    if (kick != 0.0) integrator.kick(p, first, last, kick);
}

// The kick-drift of the chunks of thread t's block that start in [from, to), each sum into
// the chunk's slot, tested against the current mean displacement.
template <bool kPendingKick>
void SingleStepSchedule::drift_chunks(int t, EngineState& s, const VerletIntegrator& integrator,
                                      std::size_t from, std::size_t to) {
    const std::size_t first = s.block[t], last = s.block[t + 1];
    auto& chunks = parts_[t].chunks;
    for (std::size_t c = from; c < to; c += kChunk)
        chunks[(c - first) / kChunk] = integrator.kick_drift<kPendingKick>(
            s, c, std::min(c + kChunk, last), s.mean_displacement);
}

void SingleStepSchedule::fold_displacements(int t) {
    DriftPart& d = parts_[t];
    d.total = {};
    for (const DisplacementSum& c : d.chunks) fold(d.total, c);
}

std::size_t SingleStepSchedule::unshared_begin(const EngineState& s, int t) const {
    std::size_t end = s.block[t];
    for (int u = 0; u < t; ++u) end = std::max(end, loads_[u].first + loads_[u].fx.size());
    return std::min(end, s.block[t + 1]);
}

std::size_t SingleStepSchedule::shared_end(const EngineState& s, int t) const {
    const std::size_t first = s.block[t];
    const std::size_t chunks = (unshared_begin(s, t) - first + kChunk - 1) / kChunk;
    return std::min(first + chunks * kChunk, s.block[t + 1]);
}

} // namespace chuteflow::core
