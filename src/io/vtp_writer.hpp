#pragma once
// Particle snapshots for ParaView: VTK XML PolyData (.vtp), one point (and one vertex
// cell) per grain with radius, velocity, angular_velocity, id, coordination and glued, the arrays
// inline in base64 ("binary" format, UInt64 size headers, little-endian); and the .pvd
// collection that lists a run's snapshots with their times.
#include "core/channel.hpp"
#include "core/glued_bed.hpp"
#include "core/particles.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace chuteflow::io {

// Grains in id order, so that point k is grain k in every snapshot; positions wrapped into
// the periodic cell (the engine lets grains stray up to ~2 D out between rebuilds). A bumpy
// base's glued grains follow as points N, N + 1, ... with `glued` = 1 (0 for the grains),
// id -1, no velocity and no coordination.
std::string vtp_snapshot(const core::Particles& particles,
                         std::span<const std::uint32_t> coordination, double time,
                         const core::Channel& channel, const core::BaseGrains& base = {});

struct SnapshotEntry {
    double time;
    std::string file; // relative to the .pvd
};
std::string pvd_collection(const std::vector<SnapshotEntry>& entries);

std::string base64(std::span<const unsigned char> bytes);

} // namespace chuteflow::io
