#include "setup/init_file.hpp"

#include "core/cell_grid.hpp"
#include "core/neighbor_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

namespace chuteflow::setup {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) {
        const auto b = cell.find_first_not_of(" \t\r");
        const auto e = cell.find_last_not_of(" \t\r");
        cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

// A line of at most kMaxLineLength characters: false at the end of the file; throws when
// the line is longer (a file that is not CSV, read no further than that).
constexpr std::size_t kMaxLineLength = 4096;
bool read_line(std::istream& in, std::string& line, const std::string& path, std::size_t row) {
    line.clear();
    for (int ch = in.get(); ch != EOF; ch = in.get()) {
        if (ch == '\n') return true;
        if (line.size() == kMaxLineLength)
            throw InitFileError(fmt::format("init.file {}: row {}: longer than {} characters: "
                                            "not a CSV row",
                                            path, row, kMaxLineLength));
        line.push_back(static_cast<char>(ch));
    }
    return !line.empty();
}

std::optional<double> parse_number(const std::string& s) {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

// Pairs overlapping by more than the bound, found through the engine's own neighbour search.
void check_pair_overlaps(const core::Particles& grains, const core::Channel& channel,
                         const std::string& path, const std::vector<std::size_t>& line_of) {
    core::Particles p = grains;
    double r_max = 0;
    for (double r : p.radius) r_max = std::max(r_max, r);
    core::CellGrid grid;
    grid.bin(p, channel, 2.0 * r_max);
    p.permute(grid.order());
    core::PairList list;
    core::NeighborList builder;
    builder.rebuild(list, p, grid, channel, 0.0, grid.order());
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::uint32_t k = list.row_begin(i); k < list.row_end(i); ++k) {
            const std::uint32_t j = list.partner(k);
            double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
            const double dz = p.z[i] - p.z[j];
            channel.minimum_image(dx, dy);
            const double overlap =
                p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
            if (overlap > kInitOverlapBound * 2.0 * std::min(p.radius[i], p.radius[j]))
                throw InitFileError(fmt::format(
                    "init.file {}: rows {} and {} overlap by {:.3g} D (more than {} of a diameter)",
                    path, line_of[p.id[i]], line_of[p.id[j]], overlap, kInitOverlapBound));
        }
    }
}

} // namespace

core::Particles read_init_file(const std::string& path, const core::Channel& channel,
                               double diameter) {
    std::ifstream in(path);
    if (!in) throw InitFileError(fmt::format("init.file {}: cannot be opened", path));
    std::string line;
    if (!read_line(in, line, path, 1))
        throw InitFileError(fmt::format("init.file {}: is empty", path));

    static constexpr std::array<const char*, 10> kColumns = {"x",  "y",  "z",  "vx", "vy",
                                                             "vz", "wx", "wy", "wz", "d"};
    const auto header = split_csv_line(line);
    std::map<std::string, std::size_t> column;
    for (std::size_t c = 0; c < header.size(); ++c) {
        if (std::find(kColumns.begin(), kColumns.end(), header[c]) == kColumns.end())
            throw InitFileError(
                fmt::format("init.file {}: row 1: unknown column '{}'", path, header[c]));
        if (!column.emplace(header[c], c).second)
            throw InitFileError(
                fmt::format("init.file {}: row 1: column '{}' appears twice", path, header[c]));
    }
    for (const char* required : {"x", "y", "z", "vx", "vy", "vz"})
        if (!column.count(required))
            throw InitFileError(
                fmt::format("init.file {}: row 1: missing column '{}'", path, required));
    const int spin_columns =
        static_cast<int>(column.count("wx") + column.count("wy") + column.count("wz"));
    if (spin_columns != 0 && spin_columns != 3)
        throw InitFileError(
            fmt::format("init.file {}: row 1: give all of wx, wy, wz or none", path));

    core::Particles p;
    std::vector<std::size_t> line_of;
    std::size_t row = 1;
    while (read_line(in, line, path, row + 1)) {
        ++row;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const auto cells = split_csv_line(line);
        if (cells.size() != header.size())
            throw InitFileError(fmt::format("init.file {}: row {}: {} values for {} columns", path,
                                            row, cells.size(), header.size()));
        std::map<std::string, double> v;
        for (const auto& [name, c] : column) {
            const auto number = parse_number(cells[c]);
            if (!number)
                throw InitFileError(
                    fmt::format("init.file {}: row {}: column {}: '{}' is not a number", path, row,
                                name, cells[c]));
            if (!std::isfinite(*number))
                throw InitFileError(fmt::format(
                    "init.file {}: row {}: column {}: value is not finite", path, row, name));
            v[name] = *number;
        }
        const double d = column.count("d") ? v["d"] : diameter;
        if (!(d > 0.0))
            throw InitFileError(
                fmt::format("init.file {}: row {}: diameter must be positive", path, row));
        double x = v["x"], y = v["y"];
        const double z = v["z"], r = 0.5 * d;
        const bool out_y = !channel.periodic_y && (y < 0.0 || y > channel.width);
        if (z < 0.0 || out_y)
            throw InitFileError(fmt::format(
                "init.file {}: row {}: grain centre ({}, {}, {}) is outside the channel", path, row,
                x, y, z));
        const double bound = kInitOverlapBound * d;
        const bool deep_y =
            !channel.periodic_y && (r - y > bound || r - (channel.width - y) > bound);
        if (r - z > bound || deep_y)
            throw InitFileError(fmt::format(
                "init.file {}: row {}: grain overlaps a wall by more than {} of its diameter", path,
                row, kInitOverlapBound));
        channel.wrap(x, y);
        p.add(x, y, z, v["vx"], v["vy"], v["vz"], spin_columns ? v["wx"] : 0.0,
              spin_columns ? v["wy"] : 0.0, spin_columns ? v["wz"] : 0.0, d);
        line_of.push_back(row);
    }
    if (p.size() == 0) throw InitFileError(fmt::format("init.file {}: holds no grains", path));
    check_pair_overlaps(p, channel, path, line_of);
    return p;
}

std::string init_file_text(const core::Particles& p, const core::Channel& channel) {
    std::string out = "x,y,z,vx,vy,vz,wx,wy,wz,d\n";
    out.reserve(out.size() + p.size() * 110);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double x = p.x[i], y = p.y[i];
        channel.wrap_into_cell(x, y);
        fmt::format_to(std::back_inserter(out),
                       "{:.9g},{:.9g},{:.9g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.9g}\n", x,
                       p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i],
                       2.0 * p.radius[i]);
    }
    return out;
}

} // namespace chuteflow::setup
