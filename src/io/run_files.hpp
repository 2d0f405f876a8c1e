#pragma once
// Formats of the run directory's files (DESIGN.md, "Run directory"): fields.csv,
// profile.csv and summary.json. Writing goes through write_file_atomically.
#include "analysis/fields.hpp"
#include "analysis/summary.hpp"

#include <string>

namespace chuteflow::io {

std::string fields_csv(const analysis::FieldMaps& maps);
// The maps back from fields.csv's columns (read_csv_columns). Throws std::runtime_error
// if the rows do not form a full grid.
analysis::FieldMaps field_maps_from_columns(const analysis::Columns& columns);
std::string profile_csv(const analysis::Profile& profile);
std::string summary_json(const analysis::Summary& s);

} // namespace chuteflow::io
