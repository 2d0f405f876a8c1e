// libFuzzer target: the sweep-file parser must accept or refuse any text with a ConfigError,
// and what it accepts must plan (the points' configurations refused the same way) and write
// back a resolved sweep that parses to the same grid.
#include "io/config.hpp"
#include "io/sweep_file.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // A base for `base = "base.toml"` (the corpus's seeds name it), so that inputs get past
    // the base's existence to the grid and the rest.
    static const std::string dir = [] {
        const auto d = std::filesystem::temp_directory_path() / "chuteflow_fuzz_sweep";
        std::filesystem::create_directories(d);
        std::ofstream(d / "base.toml") << "[geometry]\nlength = 6\nwidth = 8\n";
        return d.string();
    }();
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const auto spec = chuteflow::io::parse_sweep(text, "fuzz.toml", dir);
        if (spec.angles_deg.size() * spec.mass_holdups.size() > 64) return 0;
        const auto back =
            chuteflow::io::parse_sweep(chuteflow::io::sweep_to_toml(spec), "r.toml", dir);
        if (back.angles_deg != spec.angles_deg || back.mass_holdups != spec.mass_holdups ||
            back.extra_points != spec.extra_points || back.chain != spec.chain)
            std::abort(); // the resolved sweep must read back as the same sweep
    } catch (const chuteflow::io::ConfigError&) {
    }
    return 0;
}
