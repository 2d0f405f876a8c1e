// libFuzzer target: the checkpoint decoder must read or refuse any bytes with a
// io::CheckpointError, never crash, read out of bounds or allocate without bound. Each input is
// decoded as it is, and again with a valid checksum appended (most mutations would otherwise
// stop at the checksum, before the structure is read).
#include "io/binary_stream.hpp"
#include "io/checkpoint_file.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {
void decode(const std::string& bytes) {
    try {
        (void)chuteflow::io::decode_checkpoint(bytes);
    } catch (const chuteflow::io::CheckpointError&) {
    }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    decode(bytes);
    std::string signed_bytes = bytes;
    const std::uint64_t sum = chuteflow::io::fnv1a(bytes.data(), bytes.size());
    signed_bytes.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
    decode(signed_bytes);
    return 0;
}
