#pragma once
// Reads a numeric CSV file with a header line into named columns.
#include "analysis/summary.hpp"

#include <string>

namespace chuteflow::io {

// Throws std::runtime_error naming the file and line on a malformed row. A truncated last
// line (a run killed while writing) is ignored.
analysis::Columns read_csv_columns(const std::string& path);

} // namespace chuteflow::io
