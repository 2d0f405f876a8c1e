#pragma once
// stop.toml: run.stop_when_known's record of a run (analysis::StopState), written with each
// checkpoint and at the end, so that `analyze` averages over the window the run chose and
// copies the rule's verdict into summary.json.
#include "analysis/stop_rule.hpp"

#include <optional>
#include <string>

namespace chuteflow::io {

inline constexpr const char* kStopRecordFile = "stop.toml";

std::string stop_record_toml(const analysis::StopState& s);
// Throws std::runtime_error naming the file and what is wrong.
analysis::StopState parse_stop_record(const std::string& text, const std::string& source);
// The record in `dir`, if there is one.
std::optional<analysis::StopState> load_stop_record(const std::string& dir);

} // namespace chuteflow::io
