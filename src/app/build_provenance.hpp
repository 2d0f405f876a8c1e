#pragma once
// This build's provenance (io/provenance_comment.hpp): printed by `chuteflow --version`, written
// into performance.json and as a comment in config.toml (which summary.json repeats).
#include "io/provenance_comment.hpp"

#include <string>

namespace chuteflow::app {

using Provenance = io::Provenance;

const Provenance& build_provenance();
// "chuteflow 0.1.0 (commit ...)\ncompiler ...\nflags ...\nISA ...\n"
std::string provenance_text();

} // namespace chuteflow::app
