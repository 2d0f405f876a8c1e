#pragma once
// Which build produced a run: the version, the git commit ("-dirty" when the tree had
// uncommitted changes at build time), the compiler, its flags and the target ISA. A run
// writes it as comment lines at the end of its config.toml; summary.json repeats it, read
// back from there, so that `chuteflow analyze` on a copy of a run (any build) writes the
// run's provenance, not its own, and reproduces the run's summary.json.
#include <optional>
#include <string>
#include <string_view>

namespace chuteflow::io {

struct Provenance {
    std::string version, commit, compiler, flags, isa;
    bool operator==(const Provenance&) const = default;
};

// "\n# written by chuteflow V (commit C), COMPILER, ISA I\n# flags: F\n"
std::string provenance_comment(const Provenance& p);
// The provenance in such comment lines of a config.toml's text; none if it has none (runs
// written before the comment existed) or they do not parse.
std::optional<Provenance> provenance_from_comment(std::string_view config_text);

} // namespace chuteflow::io
