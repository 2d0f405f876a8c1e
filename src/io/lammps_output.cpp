#include "io/lammps_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace chuteflow::io {

namespace {
std::ifstream open(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot be read");
    return in;
}
} // namespace

StepTable read_ave_time(const std::string& path, std::size_t columns) {
    std::ifstream in = open(path);
    StepTable t;
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty() || line[0] == '#') continue;
        if (in.eof()) break; // no newline: a row being written when the run stopped
        std::istringstream s(line);
        std::uint64_t step = 0;
        std::vector<double> v(columns);
        if (!(s >> step)) throw std::runtime_error(fmt::format("{}:{}: no step", path, number));
        for (double& x : v)
            if (!(s >> x))
                throw std::runtime_error(
                    fmt::format("{}:{}: fewer than {} values", path, number, columns));
        t[step] = std::move(v);
    }
    return t;
}

void for_each_dump_snapshot(const std::string& path,
                            const std::function<void(const DumpSnapshot&)>& each) {
    std::ifstream in = open(path);
    std::string line;
    const auto expect = [&](const std::string& item) {
        if (!std::getline(in, line)) return false;
        if (line.rfind(item, 0) != 0)
            throw std::runtime_error(fmt::format("{}: expected '{}', read '{}'", path, item, line));
        return true;
    };
    const std::string columns = "ITEM: ATOMS id radius x y z vx vy vz";
    while (expect("ITEM: TIMESTEP")) {
        DumpSnapshot snap;
        std::size_t atoms = 0;
        if (!(in >> snap.step) || !expect("") || !expect("ITEM: NUMBER OF ATOMS") ||
            !(in >> atoms) || !expect(""))
            return; // cut short
        if (!expect("ITEM: BOX BOUNDS")) return;
        for (int k = 0; k < 3; ++k)
            if (!std::getline(in, line)) return;
        if (!expect("ITEM: ATOMS")) return;
        if (line.rfind(columns, 0) != 0)
            throw std::runtime_error(
                fmt::format("{}: the columns are not '{}' (not an export's dump)", path, columns));
        // id, then radius x y z vx vy vz; sorted by id (LAMMPS' sort is per processor's
        // chunk under MPI).
        std::vector<std::pair<std::uint64_t, std::array<double, 7>>> rows(atoms);
        for (auto& [id, r] : rows) {
            if (!(in >> id)) return; // cut short: the snapshot is not whole
            for (double& v : r)
                if (!(in >> v)) return;
        }
        std::sort(rows.begin(), rows.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [id, r] : rows)
            snap.grains.add(r[1], r[2], r[3], r[4], r[5], r[6], 0, 0, 0, 2.0 * r[0]);
        std::getline(in, line); // the rest of the last row
        each(snap);
    }
}

} // namespace chuteflow::io
