#include "io/frame_file.hpp"

#include "io/binary_stream.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace chuteflow::io {

namespace {
constexpr char kMagic[8] = {'C', 'H', 'U', 'T', 'E', 'F', 'R', 'M'};
constexpr std::uint32_t kVersion = 1;

} // namespace

std::string frames_binary(const std::vector<Frame>& frames) {
    BinaryWriter w;
    for (char c : kMagic) w.value(c);
    w.value(kVersion);
    w.value<std::uint64_t>(frames.size());
    for (const Frame& f : frames) {
        const analysis::FieldMaps& m = f.maps;
        w.value(f.t);
        w.value<std::uint64_t>(m.ny);
        w.value<std::uint64_t>(m.nz);
        w.value(m.bin_y);
        w.value(m.bin_z);
        const std::size_t n = m.ny * m.nz;
        for (const auto* v : {&m.bins.nu, &m.bins.vx, &m.bins.vy, &m.bins.vz, &m.bins.T})
            for (std::size_t k = 0; k < n; ++k) w.value(static_cast<float>((*v)[k]));
    }
    return w.bytes();
}

std::vector<Frame> parse_frames(const std::string& bytes, const std::string& source) {
    if (bytes.size() < 20 || bytes.compare(0, 8, kMagic, 8) != 0)
        throw std::runtime_error(source + ": not a chuteflow frames file");
    BinaryReader r(bytes, 8);
    std::vector<Frame> frames;
    try {
        if (r.value<std::uint32_t>() != kVersion)
            throw std::runtime_error("a version this build does not read");
        const auto count = r.value<std::uint64_t>();
        for (std::uint64_t k = 0; k < count; ++k) {
            Frame f;
            f.t = r.value<double>();
            analysis::FieldMaps& m = f.maps;
            m.ny = r.value<std::uint64_t>();
            m.nz = r.value<std::uint64_t>();
            m.bin_y = r.value<double>();
            m.bin_z = r.value<double>();
            if (m.ny == 0 || m.nz == 0 || m.ny > (1u << 24) || m.nz > (1u << 24))
                throw std::runtime_error("a frame's grid is not a grid");
            const std::size_t n = m.ny * m.nz;
            for (auto* v : {&m.bins.nu, &m.bins.vx, &m.bins.vy, &m.bins.vz, &m.bins.T}) {
                const auto values = r.vector_of<float>(n);
                v->assign(values.begin(), values.end());
            }
            frames.push_back(std::move(f));
        }
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(source + ": " + e.what());
    }
    if (!r.at_end()) throw std::runtime_error(source + ": trailing data");
    return frames;
}

} // namespace chuteflow::io
