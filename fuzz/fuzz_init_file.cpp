// libFuzzer target: the init-file reader must accept or refuse any file with an
// InitFileError, never crash or throw anything else.
#include "setup/init_file.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/chuteflow_fuzz_init_" + std::to_string(getpid()) + ".csv";
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        (void)chuteflow::setup::read_init_file(path, {10.0, 10.0, false}, 1.0);
    } catch (const chuteflow::setup::InitFileError&) {
    }
    return 0;
}
