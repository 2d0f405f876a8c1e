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
        // (Without either flow key the holdup is the default: a wide channel is many grains.)
        if (config.flow.particles && *config.flow.particles > 2000) return 0;
        const double holdup = config.flow.mass_holdup.value_or(chuteflow::io::kDefaultMassHoldup);
        if (!config.flow.particles &&
            holdup * config.geometry.length * config.geometry.width > 4000)
            return 0;
        if (!config.init.file.empty()) return 0;
        (void)chuteflow::app::prepare_run(config);
    } catch (const chuteflow::io::ConfigError&) {
    }
    return 0;
}
