#include "io/checkpoint_file.hpp"

#include "io/atomic_file.hpp"
#include "io/binary_stream.hpp"
#include "io/whole_file.hpp"

#include <filesystem>

namespace chuteflow::io {

namespace fs = std::filesystem;

namespace {
constexpr char kMagic[8] = {'C', 'H', 'U', 'T', 'E', 'C', 'K', 'P'};

void put(io::BinaryWriter& w, const core::Vec3& v) {
    w.value(v.x);
    w.value(v.y);
    w.value(v.z);
}
core::Vec3 get_vec3(io::BinaryReader& r) {
    core::Vec3 v;
    v.x = r.value<double>();
    v.y = r.value<double>();
    v.z = r.value<double>();
    return v;
}

// Version 9 added the stress: the residual's tensor (in place of its trace), the contacts'
// sums, three moments per bin of a block and the side walls' load by height. An older build's sums
// are read past (see decode_checkpoint: usable only if they hold no sample) and written from the
// trace.
constexpr std::uint32_t kStressVersion = 9;
// Version 11 wrote the stop rule's half labels as strings ("rest"; one character before) and
// added the basal profile's sums (measure::FieldAccumulator::State::base).
constexpr std::uint32_t kLabelVersion = 11;
// Version 12 wrote the contact histories' layout (core::HistoryLayout: components and swap
// signs) before the arrays, and as many arrays per store as it has components (older: 3).
constexpr std::uint32_t kHistoryLayoutVersion = 12;
// Version 13 wrote the stop rule's seen_at (where saturation was seen; the window's start may
// have moved on from it). Older: the window's start.
constexpr std::uint32_t kSeenAtVersion = 13;

void put(io::BinaryWriter& w, const core::HistoryLayout& l) {
    w.value<std::uint32_t>(static_cast<std::uint32_t>(l.components));
    for (int h = 0; h < l.components; ++h) w.value(l.swap_sign[h]);
}
core::HistoryLayout get_history_layout(io::BinaryReader& r) {
    core::HistoryLayout l;
    const auto components = r.value<std::uint32_t>();
    if (components > core::HistoryLayout::kMaxComponents)
        throw std::runtime_error("a contact history of " + std::to_string(components) +
                                 " components");
    l.components = static_cast<int>(components);
    for (int h = 0; h < l.components; ++h) l.swap_sign[h] = r.value<double>();
    return l;
}
// The state's stores laid out as `l`, empty (before they are read).
void set_history_layout(core::EngineState& e, const core::HistoryLayout& l) {
    e.list = core::PairList(l);
    for (auto& slot : e.boundary_history.slot) slot = core::ContactHistory(l);
}

void put(io::BinaryWriter& w, const measure::BinSums& s, std::uint32_t version) {
    for (const auto* v : {&s.volume, &s.mass, &s.px, &s.py, &s.pz}) w.vector(*v);
    if (version < kStressVersion) {
        std::vector<double> trace(s.size());
        for (std::size_t b = 0; b < trace.size(); ++b)
            trace[b] = s.kinetic[0][b] + s.kinetic[1][b] + s.kinetic[2][b];
        w.vector(trace);
        w.vector(s.dof);
        return;
    }
    w.vector(s.dof);
    for (const auto& v : s.kinetic) w.vector(v);
    for (const auto& v : s.contact) w.vector(v);
}
measure::BinSums get_sums(io::BinaryReader& r, std::uint32_t version) {
    measure::BinSums s;
    for (auto* v : {&s.volume, &s.mass, &s.px, &s.py, &s.pz}) *v = r.vector<double>();
    if (version < kStressVersion) r.vector<double>(); // the residual's trace
    s.dof = r.vector<double>();
    if (version >= kStressVersion) {
        for (auto& v : s.kinetic) v = r.vector<double>();
        for (auto& v : s.contact) v = r.vector<double>();
    }
    return s;
}
// A block's moments in an older layout: each bin's first 24.
std::vector<double> block_moments(const measure::BlockMoments& b, std::uint32_t version) {
    if (version >= kStressVersion) return b.m;
    constexpr std::size_t kOld = 24;
    std::vector<double> old;
    for (std::size_t k = 0; k < b.size(); ++k)
        old.insert(old.end(), b.m.begin() + k * measure::BlockMoments::kPerBin,
                   b.m.begin() + k * measure::BlockMoments::kPerBin + kOld);
    return old;
}
void put(io::BinaryWriter& w, const measure::FieldAccumulator::State& f, std::uint32_t version) {
    w.value<std::uint64_t>(f.samples);
    if (version >= kStressVersion) w.value<std::uint64_t>(f.contact_samples);
    put(w, f.grid, version);
    put(w, f.centre, version);
    w.value<std::uint64_t>(f.block_samples_seen);
    w.vector(block_moments(f.grid_block, version));
    w.vector(block_moments(f.centre_block, version));
    if (version >= kStressVersion)
        for (const auto& v : f.walls) w.vector(v);
    if (version >= kLabelVersion) {
        w.value<std::uint64_t>(f.base_samples);
        for (const auto* v : {&f.base.volume, &f.base.mass, &f.base.px}) w.vector(*v);
    }
}
// An older build's sums hold no stress: kept only when empty (`usable` is cleared otherwise).
measure::FieldAccumulator::State get_field_state(io::BinaryReader& r, std::uint32_t version,
                                                 bool& usable) {
    measure::FieldAccumulator::State f;
    f.samples = r.value<std::uint64_t>();
    if (version >= kStressVersion) f.contact_samples = r.value<std::uint64_t>();
    f.grid = get_sums(r, version);
    f.centre = get_sums(r, version);
    f.block_samples_seen = r.value<std::uint64_t>();
    f.grid_block.m = r.vector<double>();
    f.centre_block.m = r.vector<double>();
    if (version >= kStressVersion)
        for (auto& v : f.walls) v = r.vector<double>();
    if (version >= kLabelVersion) { // older: no basal profile (base_samples 0)
        f.base_samples = r.value<std::uint64_t>();
        for (auto* v : {&f.base.volume, &f.base.mass, &f.base.px}) *v = r.vector<double>();
    }
    if (version < kStressVersion) {
        usable = usable && f.samples == 0;
        f = {};
    }
    return f;
}

void put(io::BinaryWriter& w, const analysis::StopState& s, std::uint32_t version) {
    w.value<std::uint8_t>(s.averaging ? 1 : 0);
    w.value<std::uint8_t>(s.at_rest ? 1 : 0);
    w.value<std::uint8_t>(static_cast<std::uint8_t>(s.reason));
    for (double v : {s.saturated_at, s.half, s.remaining, s.tolerance, s.least_window}) w.value(v);
    w.vector(std::vector<char>(s.unmet.begin(), s.unmet.end()));
    for (const std::string* l : {&s.first_half, &s.second_half}) {
        if (version < kLabelVersion)
            w.value(l->size() == 1 ? (*l)[0] : '?');
        else
            w.vector(std::vector<char>(l->begin(), l->end()));
    }
    if (version >= kSeenAtVersion) w.value(s.seen_at);
}
analysis::StopState get_stop_state(io::BinaryReader& r, std::uint32_t version) {
    analysis::StopState s;
    s.averaging = r.value<std::uint8_t>() != 0;
    s.at_rest = r.value<std::uint8_t>() != 0;
    const auto reason = r.value<std::uint8_t>();
    if (reason > static_cast<std::uint8_t>(analysis::StopReason::cap))
        throw std::runtime_error("unknown stop reason");
    s.reason = static_cast<analysis::StopReason>(reason);
    for (double* v : {&s.saturated_at, &s.half, &s.remaining, &s.tolerance, &s.least_window})
        *v = r.value<double>();
    const auto unmet = r.vector<char>();
    s.unmet.assign(unmet.begin(), unmet.end());
    for (std::string* l : {&s.first_half, &s.second_half}) {
        if (version < kLabelVersion) {
            *l = std::string(1, r.value<char>());
        } else {
            const auto text = r.vector<char>();
            l->assign(text.begin(), text.end());
        }
    }
    s.seen_at = version >= kSeenAtVersion ? r.value<double>() : s.saturated_at;
    return s;
}

// Version 1's sums (volume, mass, momentum, m v^2): read past, not kept.
void skip_version1_sums(io::BinaryReader& r) {
    for (int k = 0; k < 6; ++k) r.vector<double>();
}

// Calls `f` on every array of the engine state, in the checkpoint's order (one list for the
// writer and the reader, so that they cannot disagree). State is EngineState, const or not.
template <typename State, typename F>
void for_each_engine_array(State& e, F&& f, std::uint32_t version = kCheckpointVersion) {
    auto& p = e.particles;
    for (auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                    &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inv_mass, &p.inv_inertia})
        f(*a);
    f(p.id);
    // Version 4 added the bumpy base's slots (empty arrays for a flat base).
    const int slots = version >= 4 ? core::BoundaryHistory::kSlots : core::BoundaryHistory::kPlanes;
    for (int k = 0; k < slots; ++k)
        for (int h = 0; h < e.boundary_history.slot[k].components(); ++h)
            f(e.boundary_history.slot[k].values(h));
    if (version >= 4)
        for (auto& b : e.boundary_history.base_grain) f(b);
    static_assert(sizeof(core::BoundaryHistory::Mask) == 1,
                  "the slot mask is written as bytes: a wider one needs a version that reads them");
    f(e.boundary_history.touching);
    for (auto* a : {&e.list.row_starts(), &e.list.partners()}) f(*a);
    for (int h = 0; h < e.list.history().components(); ++h) f(e.list.history().values(h));
    for (auto* a : {&e.x0, &e.y0, &e.z0}) f(*a);
}
} // namespace

std::string encode_checkpoint(const RunCheckpoint& c, std::uint32_t version) {
    if (version < 2 || version > kCheckpointVersion)
        throw CheckpointError("cannot write version " + std::to_string(version));
    io::BinaryWriter w;
    for (char ch : kMagic) w.value(ch);
    w.value(version);
    const core::EngineState& e = c.engine;
    w.value(e.step);
    w.value(e.rebuilds);
    if (version >= kHistoryLayoutVersion) {
        put(w, e.list.history().layout());
    } else if (e.list.history().components() != 3) {
        throw CheckpointError("version " + std::to_string(version) +
                              " holds 3 history components per contact");
    }
    for_each_engine_array(
        e, [&w](const auto& v) { w.vector(v); }, version);
    put(w, e.mean_displacement);
    put(w, e.boundary.base);
    put(w, e.boundary.left);
    put(w, e.boundary.right);
    w.value(e.max_overlap);
    if (version >= 5) {
        w.value(e.list_skin);
        w.value(e.built_at);
    }
    std::vector<std::uint64_t> block(e.block.begin(), e.block.end());
    w.vector(block);
    put(w, c.fields, version);
    w.value(c.field_start);
    w.value(c.field_stop);
    w.value<std::uint8_t>(c.steady_seen ? 1 : 0);
    w.value(c.end_step);
    w.value(c.timeseries_bytes);
    if (version >= 3) {
        const measure::TimeseriesObserver::Partial& ts = c.timeseries_partial;
        for (const auto* v : {&ts.sum.base, &ts.sum.left, &ts.sum.right}) put(w, *v);
        w.value(ts.steps);
    }
    if (version >= 6) {
        w.value<std::uint64_t>(c.segments.size());
        for (const RunSegment& s : c.segments) {
            w.value(s.from_step);
            w.value(s.to_step);
            w.value(s.threads);
            w.value(s.elapsed_s);
            if (version >= 10) w.value(s.cpu_s);
        }
    }
    if (version >= 7) {
        w.value<std::uint8_t>(c.known_stop ? 1 : 0);
        if (c.known_stop) {
            put(w, c.known_stop->state, version);
            put(w, c.known_stop->first_half, version);
            put(w, c.known_stop->second_half, version);
        }
    }
    if (version >= 8) w.vector(std::vector<char>(c.config_text.begin(), c.config_text.end()));
    std::string bytes = w.bytes();
    const std::uint64_t sum = io::fnv1a(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
    return bytes;
}

RunCheckpoint decode_checkpoint(const std::string& bytes) {
    if (bytes.size() < sizeof(kMagic) + 4 + 8 || bytes.compare(0, 8, kMagic, 8) != 0)
        throw CheckpointError("not a chuteflow checkpoint");
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    if (stored != io::fnv1a(bytes.data(), bytes.size() - 8))
        throw CheckpointError("checksum mismatch (corrupted or truncated)");
    io::BinaryReader r(bytes, 8, bytes.size() - 8);
    const auto version = r.value<std::uint32_t>();
    if (version < 1 || version > kCheckpointVersion)
        throw CheckpointError("version " + std::to_string(version) + ", this build reads " +
                              std::to_string(kCheckpointVersion));
    RunCheckpoint c;
    try {
        core::EngineState& e = c.engine;
        e.step = r.value<std::uint64_t>();
        e.rebuilds = r.value<std::uint64_t>();
        set_history_layout(e, version >= kHistoryLayoutVersion ? get_history_layout(r)
                                                               : core::HistoryLayout{});
        for_each_engine_array(
            e, [&r](auto& v) { r.vector(v); }, version);
        e.mean_displacement = get_vec3(r);
        e.boundary.base = get_vec3(r);
        e.boundary.left = get_vec3(r);
        e.boundary.right = get_vec3(r);
        e.max_overlap = r.value<double>();
        if (version >= 5) {
            e.list_skin = r.value<double>();
            e.built_at = r.value<std::uint64_t>();
        } else { // the list's skin unknown (0): the engine rebuilds it before its first step
            e.built_at = e.step;
        }
        const auto block = r.vector<std::uint64_t>();
        e.block.assign(block.begin(), block.end());
        if (version == 1) {
            const auto samples = r.value<std::uint64_t>();
            skip_version1_sums(r);
            skip_version1_sums(r);
            // No samples yet: empty sums of either kind are the same.
            c.fields_usable = samples == 0;
        } else {
            c.fields = get_field_state(r, version, c.fields_usable);
        }
        c.field_start = r.value<double>();
        c.field_stop = r.value<double>();
        c.steady_seen = r.value<std::uint8_t>() != 0;
        c.end_step = r.value<std::uint64_t>();
        c.timeseries_bytes = r.value<std::uint64_t>();
        if (version >= 3) {
            measure::TimeseriesObserver::Partial& ts = c.timeseries_partial;
            for (auto* v : {&ts.sum.base, &ts.sum.left, &ts.sum.right}) *v = get_vec3(r);
            ts.steps = r.value<std::uint64_t>();
        }
        if (version >= 6) {
            const auto n = r.value<std::uint64_t>();
            for (std::uint64_t k = 0; k < n; ++k) {
                RunSegment s;
                s.from_step = r.value<std::uint64_t>();
                s.to_step = r.value<std::uint64_t>();
                s.threads = r.value<std::uint32_t>();
                s.elapsed_s = r.value<double>();
                if (version >= 10) s.cpu_s = r.value<double>();
                c.segments.push_back(s);
            }
        } else if (e.step > 0) {
            c.segments.push_back({.from_step = 0, .to_step = e.step});
        }
        if (version >= 7 && r.value<std::uint8_t>() != 0) {
            KnownStopState k;
            k.state = get_stop_state(r, version);
            k.first_half = get_field_state(r, version, c.fields_usable);
            k.second_half = get_field_state(r, version, c.fields_usable);
            c.known_stop = std::move(k);
        }
        if (version >= 8) {
            const auto text = r.vector<char>();
            c.config_text.assign(text.begin(), text.end());
        }
    } catch (const std::runtime_error& e) {
        throw CheckpointError(e.what());
    }
    if (!r.at_end()) throw CheckpointError("trailing data");
    return c;
}

void write_checkpoint(const std::string& dir, const RunCheckpoint& c) {
    const fs::path d(dir);
    io::write_file_atomically((d / kNewCheckpointFile).string(), encode_checkpoint(c));
    if (fs::exists(d / kCheckpointFile))
        fs::rename(d / kCheckpointFile, d / kPreviousCheckpointFile);
    fs::rename(d / kNewCheckpointFile, d / kCheckpointFile);
}

std::optional<RunCheckpoint> load_latest_checkpoint(const std::string& dir, std::string& skipped) {
    std::optional<RunCheckpoint> best;
    bool any = false;
    for (const char* name : {kCheckpointFile, kNewCheckpointFile, kPreviousCheckpointFile}) {
        const fs::path path = fs::path(dir) / name;
        if (!fs::exists(path)) continue;
        any = true;
        try {
            RunCheckpoint c = decode_checkpoint(read_whole_file(path.string()).value_or(""));
            if (!best || c.engine.step > best->engine.step) best = std::move(c);
        } catch (const CheckpointError& e) {
            skipped += path.string() + ": " + e.what() + "\n";
        }
    }
    if (any && !best) throw CheckpointError(dir + ": no valid checkpoint:\n" + skipped);
    return best;
}

} // namespace chuteflow::io
