#include "io/vtp_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <numeric>

namespace chuteflow::io {

static_assert(std::endian::native == std::endian::little,
              "the snapshots are declared little-endian");

namespace {

// A "binary" DataArray: base64 of (UInt64 byte count, then the values), one stream.
template <typename T>
std::string data_array(const std::string& attributes, const std::vector<T>& values) {
    const std::uint64_t bytes = values.size() * sizeof(T);
    std::vector<unsigned char> raw(sizeof bytes + bytes);
    std::memcpy(raw.data(), &bytes, sizeof bytes);
    if (bytes) std::memcpy(raw.data() + sizeof bytes, values.data(), bytes);
    return fmt::format("        <DataArray {} format=\"binary\">{}</DataArray>\n", attributes,
                       base64(raw));
}

} // namespace

std::string base64(std::span<const unsigned char> in) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    std::size_t k = 0;
    for (; k + 2 < in.size(); k += 3) {
        const std::uint32_t v = (in[k] << 16) | (in[k + 1] << 8) | in[k + 2];
        for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
    }
    if (k < in.size()) {
        const bool two = k + 1 < in.size();
        const std::uint32_t v = (in[k] << 16) | (two ? in[k + 1] << 8 : 0);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += two ? kAlphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

std::string vtp_snapshot(const core::Particles& p, std::span<const std::uint32_t> coordination,
                         double time, const core::Channel& channel, const core::BaseGrains& base) {
    const std::size_t grains = p.size(), n = grains + base.x.size();
    std::vector<std::size_t> by_id(grains);
    for (std::size_t i = 0; i < grains; ++i) by_id[i] = i;
    std::sort(by_id.begin(), by_id.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
    std::vector<double> points, velocity, spin, radius;
    std::vector<std::int64_t> ids, connectivity(n), offsets(n);
    std::vector<std::int32_t> contacts, glued(n, 0);
    for (std::size_t i : by_id) {
        double x = p.x[i], y = p.y[i];
        channel.wrap_into_cell(x, y);
        points.insert(points.end(), {x, y, p.z[i]});
        velocity.insert(velocity.end(), {p.vx[i], p.vy[i], p.vz[i]});
        spin.insert(spin.end(), {p.wx[i], p.wy[i], p.wz[i]});
        radius.push_back(p.radius[i]);
        ids.push_back(p.id[i]);
        contacts.push_back(static_cast<std::int32_t>(coordination[i]));
    }
    for (std::size_t b = 0; b < base.x.size(); ++b) {
        points.insert(points.end(), {base.x[b], base.y[b], base.radius});
        velocity.insert(velocity.end(), {0.0, 0.0, 0.0});
        spin.insert(spin.end(), {0.0, 0.0, 0.0});
        radius.push_back(base.radius);
        ids.push_back(-1);
        contacts.push_back(0);
        glued[grains + b] = 1;
    }
    std::iota(connectivity.begin(), connectivity.end(), 0);
    std::iota(offsets.begin(), offsets.end(), 1);
    std::string out =
        fmt::format("<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n"
                    "  <PolyData>\n"
                    "    <FieldData>\n"
                    "      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" "
                    "format=\"ascii\">{}</DataArray>\n"
                    "    </FieldData>\n"
                    "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
                    "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
                    "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n",
                    time, n, n);
    out += data_array("type=\"Float64\" Name=\"radius\"", radius);
    out += data_array("type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"", velocity);
    out += data_array("type=\"Float64\" Name=\"angular_velocity\" NumberOfComponents=\"3\"", spin);
    out += data_array("type=\"Int64\" Name=\"id\"", ids);
    out += data_array("type=\"Int32\" Name=\"coordination\"", contacts);
    out += data_array("type=\"Int32\" Name=\"glued\"", glued);
    out += "      </PointData>\n      <Points>\n";
    out += data_array("type=\"Float64\" Name=\"position\" NumberOfComponents=\"3\"", points);
    out += "      </Points>\n      <Verts>\n";
    out += data_array("type=\"Int64\" Name=\"connectivity\"", connectivity);
    out += data_array("type=\"Int64\" Name=\"offsets\"", offsets);
    out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    return out;
}

std::string pvd_collection(const std::vector<SnapshotEntry>& entries) {
    std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                      "byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const auto& e : entries)
        out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                           e.time, e.file);
    return out + "  </Collection>\n</VTKFile>\n";
}

} // namespace chuteflow::io
