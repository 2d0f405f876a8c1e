#pragma once
// Which build produced a result: the version, the git commit ("-dirty" when the tree had
// uncommitted changes at build time), the compiler, its flags and the target ISA. Printed by
// `chuteflow --version`, written into performance.json and as a comment in config.toml.
#include <string>

namespace chuteflow::app {

struct Provenance {
    std::string version, commit, compiler, flags, isa;
};

const Provenance& build_provenance();
// "chuteflow 0.1.0 (commit ...)\ncompiler ...\nflags ...\nISA ...\n"
std::string provenance_text();

} // namespace chuteflow::app
