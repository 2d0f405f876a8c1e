#pragma once
// Seeded random numbers with a portable sequence: std::mt19937_64's output is fixed by the
// standard, the std distributions are not, so the transforms are written here.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace chuteflow::setup {

class Random {
public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    // Uniform in [0, 1).
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    // Standard normal (Box-Muller; the second value is discarded for simplicity).
    double normal() {
        const double u1 = 1.0 - uniform(); // (0, 1]
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    // Uniform integer in [0, n).
    std::uint64_t below(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * n); }

private:
    std::mt19937_64 engine_;
};

} // namespace chuteflow::setup
