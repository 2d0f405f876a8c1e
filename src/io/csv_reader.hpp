#pragma once
// Reads a numeric CSV file with a header line into named columns.
#include "analysis/summary.hpp"

#include <istream>
#include <string>

namespace chuteflow::io {

// Throws std::runtime_error naming the file and line on a malformed row. A truncated last
// line (a run killed while writing) is ignored.
analysis::Columns read_csv_columns(const std::string& path);
// The same from a stream; `path` names it in the errors.
analysis::Columns parse_csv_columns(std::istream& in, const std::string& path);

} // namespace chuteflow::io
