#pragma once
// Little binary (de)serialisation helpers for checkpoints: values in the machine's native
// layout (checkpoints are for resuming on the same kind of machine), vectors as a 64-bit
// length followed by their elements; a reader that checks every bound.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace chuteflow::io {

class BinaryWriter {
public:
    template <typename T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* b = reinterpret_cast<const char*>(&v);
        out_.append(b, sizeof(T));
    }
    template <typename T, typename Allocator>
    void vector(const std::vector<T, Allocator>& v) {
        value<std::uint64_t>(v.size());
        if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    const std::string& bytes() const { return out_; }

private:
    std::string out_;
};

class BinaryReader {
public:
    explicit BinaryReader(const std::string& bytes, std::size_t begin = 0,
                          std::size_t end = std::string::npos)
        : bytes_(bytes), at_(begin), end_(std::min(end, bytes.size())) {}
    template <typename T>
    T value() {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T));
        T v;
        std::memcpy(&v, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
        return v;
    }
    template <typename T, typename Allocator = std::allocator<T>>
    std::vector<T, Allocator> vector() {
        const auto n = value<std::uint64_t>();
        if (n > (end_ - at_) / sizeof(T)) throw std::runtime_error("truncated data");
        std::vector<T, Allocator> v(n);
        if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
        at_ += n * sizeof(T);
        return v;
    }
    // `n` values without a length before them (their count known from elsewhere).
    template <typename T>
    std::vector<T> vector_of(std::size_t n) {
        static_assert(std::is_trivially_copyable_v<T>);
        if (n > (end_ - at_) / sizeof(T)) throw std::runtime_error("truncated data");
        std::vector<T> v(n);
        if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
        at_ += n * sizeof(T);
        return v;
    }
    // Reads a vector into `v`, whatever its allocator.
    template <typename T, typename Allocator>
    void vector(std::vector<T, Allocator>& v) {
        v = vector<T, Allocator>();
    }
    bool at_end() const { return at_ == end_; }

private:
    void need(std::size_t n) const {
        if (end_ - at_ < n) throw std::runtime_error("truncated data");
    }
    const std::string& bytes_;
    std::size_t at_, end_;
};

// 64-bit FNV-1a: detects corruption (not tampering).
inline std::uint64_t fnv1a(const char* data, std::size_t n) {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t k = 0; k < n; ++k) {
        h ^= static_cast<unsigned char>(data[k]);
        h *= 1099511628211ull;
    }
    return h;
}

} // namespace chuteflow::io
