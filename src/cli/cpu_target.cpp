// Compiled with the build's own flags: its predefined ISA macros say what the build needs.
// Only constant data here (no code of the target ISA runs to read it).
#include "cli/cpu_check.hpp"

namespace chuteflow::cli {

#if defined(__SSE4_2__)
#define CHUTEFLOW_HAS_SSE42 true
#else
#define CHUTEFLOW_HAS_SSE42 false
#endif
#if defined(__AVX__)
#define CHUTEFLOW_HAS_AVX true
#else
#define CHUTEFLOW_HAS_AVX false
#endif
#if defined(__AVX2__)
#define CHUTEFLOW_HAS_AVX2 true
#else
#define CHUTEFLOW_HAS_AVX2 false
#endif
#if defined(__FMA__)
#define CHUTEFLOW_HAS_FMA true
#else
#define CHUTEFLOW_HAS_FMA false
#endif
#if defined(__BMI2__)
#define CHUTEFLOW_HAS_BMI2 true
#else
#define CHUTEFLOW_HAS_BMI2 false
#endif
#if defined(__AVX512F__)
#define CHUTEFLOW_HAS_AVX512F true
#else
#define CHUTEFLOW_HAS_AVX512F false
#endif
#if defined(__AVX512VL__)
#define CHUTEFLOW_HAS_AVX512VL true
#else
#define CHUTEFLOW_HAS_AVX512VL false
#endif
#if defined(__AVX512BW__)
#define CHUTEFLOW_HAS_AVX512BW true
#else
#define CHUTEFLOW_HAS_AVX512BW false
#endif
#if defined(__AVX512DQ__)
#define CHUTEFLOW_HAS_AVX512DQ true
#else
#define CHUTEFLOW_HAS_AVX512DQ false
#endif

constexpr TargetFeature kTargetFeatures[] = {
    {"sse4.2", CHUTEFLOW_HAS_SSE42},      {"avx", CHUTEFLOW_HAS_AVX},
    {"avx2", CHUTEFLOW_HAS_AVX2},         {"fma", CHUTEFLOW_HAS_FMA},
    {"bmi2", CHUTEFLOW_HAS_BMI2},         {"avx512f", CHUTEFLOW_HAS_AVX512F},
    {"avx512vl", CHUTEFLOW_HAS_AVX512VL}, {"avx512bw", CHUTEFLOW_HAS_AVX512BW},
    {"avx512dq", CHUTEFLOW_HAS_AVX512DQ},
};
constexpr std::size_t kTargetFeatureCount = sizeof(kTargetFeatures) / sizeof(kTargetFeatures[0]);
constexpr char kTargetArch[] = CHUTEFLOW_TARGET_ARCH;

} // namespace chuteflow::cli
