#pragma once
// `chuteflow report DIR`: the figures of a run or a sweep and report.html, drawn by
// python/chuteflow_report.py (Python 3 + matplotlib from Debian) into DIR/report.
#include <string>
#include <vector>

namespace chuteflow::app {

// Returns the files written. Throws std::runtime_error with one line when Python or
// matplotlib is missing, or when the directory lacks the data (named).
std::vector<std::string> make_report(const std::string& dir);

} // namespace chuteflow::app
