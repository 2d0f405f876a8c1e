#pragma once
// Formats of the run directory's files (DESIGN.md, "Run directory"): fields.csv,
// profile.csv and summary.json. Writing goes through write_file_atomically.
#include "analysis/fields.hpp"
#include "analysis/summary.hpp"
#include "io/json_writer.hpp"
#include "io/provenance_comment.hpp"

#include <optional>
#include <string>

namespace chuteflow::io {

std::string fields_csv(const analysis::FieldMaps& maps);
// The maps back from fields.csv's columns (read_csv_columns). Throws std::runtime_error
// if the rows do not form a full grid.
analysis::FieldMaps field_maps_from_columns(const analysis::Columns& columns);
std::string profile_csv(const analysis::Profile& profile);
// wall_profile.csv: z, walls_fx, walls_fz, walls_normal (see analysis::WallProfile).
std::string wall_profile_csv(const analysis::WallProfile& walls);
// base_profile.csv: the basal profile in fine bins (z, nu, vx), for the ordered layers.
std::string base_profile_csv(const analysis::Profile& base);
// And back (bin, nu, vx); throws std::runtime_error naming `source` on a malformed table.
analysis::Profile base_profile_from_columns(const analysis::Columns& c, const std::string& source);
// The run's provenance (the build that ran it; none for a run written before config.toml
// recorded it) ends the summary: chuteflow_version, chuteflow_commit, build_compiler,
// build_flags, build_isa (null without one), as in performance.json.
std::string summary_json(const analysis::Summary& s, const std::optional<Provenance>& run);
// Those five keys (null without a provenance), in summary.json and performance.json.
void provenance_json(JsonObject& j, const std::optional<Provenance>& p);

} // namespace chuteflow::io
