// libFuzzer target: the configuration parser must accept or refuse any text with a
// ConfigError, never crash or throw anything else.
#include "app/prepared_run.hpp"
#include "io/config.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const auto config = chuteflow::io::parse_config(text, "fuzz.toml", "/tmp");
        // Resolve it too, but keep the packing small: the fuzzer is not here to fill memory.
        if (config.flow.particles && *config.flow.particles > 2000) return 0;
        if (config.flow.mass_holdup &&
            *config.flow.mass_holdup * config.geometry.length * config.geometry.width > 4000)
            return 0;
        if (!config.init.file.empty()) return 0;
        (void)chuteflow::app::prepare_run(config);
    } catch (const chuteflow::io::ConfigError&) {
    }
    return 0;
}
