// libFuzzer target: the CSV reader (time series, fields, profiles) and the stop record must
// read or refuse any text with a std::runtime_error naming the file, never crash.
#include "io/csv_reader.hpp"
#include "io/stop_record.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        std::istringstream in(text);
        (void)chuteflow::io::parse_csv_columns(in, "fuzz.csv");
    } catch (const std::runtime_error&) {
    }
    try {
        (void)chuteflow::io::parse_stop_record(text, "stop.toml");
    } catch (const std::runtime_error&) {
    }
    return 0;
}
