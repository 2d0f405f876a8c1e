#pragma once
// Formats of the run directory's files (DESIGN.md, "Run directory"): fields.csv,
// profile.csv and summary.json. Writing goes through write_file_atomically.
#include "analysis/fields.hpp"
#include "analysis/summary.hpp"

#include <string>

namespace chuteflow::io {

std::string fields_csv(const analysis::FieldMaps& maps);
std::string profile_csv(const analysis::Profile& profile);
std::string summary_json(const analysis::Summary& s);

} // namespace chuteflow::io
