#pragma once
// The binary copy of fields.csv: fields.h5, with one 2-D dataset (nz x ny, y fastest) per
// field — nu, vx, vy, vz, T — the bin centres y (ny) and z (nz), and the bin sizes as
// attributes bin_y, bin_z of the root group. Written to a temporary name, then renamed.
#include "analysis/fields.hpp"

#include <string>

namespace chuteflow::io {

// Throws std::runtime_error naming the path on failure.
void write_fields_hdf5(const std::string& path, const analysis::FieldMaps& maps);

} // namespace chuteflow::io
