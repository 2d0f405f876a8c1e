#pragma once
// Whether this CPU can run this build: the instruction-set extensions the compiler was
// allowed to use (its predefined macros) against those the CPU reports (cpuid, through
// GCC's __builtin_cpu_supports). cpu_check.cpp is compiled for the baseline ISA and runs
// the check from a constructor before main, so that a binary built with -march=native on one
// node and started on an older one says what is missing (exit 4) instead of dying with
// SIGILL. What the build targets is plain data from cpu_target.cpp, compiled with the
// build's flags (reading it runs none of their instructions).
#include <cstddef>
#include <string>

namespace chuteflow::cli {

struct TargetFeature {
    const char* name; // as __builtin_cpu_supports spells it
    bool needed;      // the build's compiler targeted it
};
extern const TargetFeature kTargetFeatures[];
extern const std::size_t kTargetFeatureCount;
extern const char kTargetArch[];

// The extensions this build needs that the CPU lacks, space-separated; empty when it can
// run. CHUTEFLOW_FAKE_CPU_LACKS (a space-separated list, e.g. "avx512f") pretends the CPU
// lacks those, for tests.
std::string missing_cpu_features();

} // namespace chuteflow::cli
