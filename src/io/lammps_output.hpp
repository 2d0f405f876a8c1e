#pragma once
// Readers of what an exported LAMMPS run writes (io/lammps_input.hpp): the `fix ave/time`
// tables (state, loads, levels) and the window's dump of the grains. A run interrupted midway
// reads up to its last whole row or snapshot.
#include "core/particles.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace chuteflow::io {

// A `fix ave/time` file: for each step written, its values in column order. Lines starting
// with '#' are comments; a line that is not whole (an interrupted write) ends the table.
// Throws std::runtime_error naming the file if it cannot be read or a row is malformed.
using StepTable = std::map<std::uint64_t, std::vector<double>>;
StepTable read_ave_time(const std::string& path, std::size_t columns);

// One snapshot of a `dump custom ... id radius x y z vx vy vz`, grains in id order (spins
// are not dumped: zero).
struct DumpSnapshot {
    std::uint64_t step = 0;
    core::Particles grains;
};
// Calls `each` for every whole snapshot of the dump in file order. Throws std::runtime_error
// naming the file for a snapshot whose columns are not the export's.
void for_each_dump_snapshot(const std::string& path,
                            const std::function<void(const DumpSnapshot&)>& each);

} // namespace chuteflow::io
