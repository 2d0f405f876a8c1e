#include "cli/cpu_check.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace chuteflow::cli {

namespace {

bool cpu_has(const std::string& name) {
#if defined(__x86_64__)
    // __builtin_cpu_supports needs a literal: one branch per feature.
    if (name == "sse4.2") return __builtin_cpu_supports("sse4.2");
    if (name == "avx") return __builtin_cpu_supports("avx");
    if (name == "avx2") return __builtin_cpu_supports("avx2");
    if (name == "fma") return __builtin_cpu_supports("fma");
    if (name == "bmi2") return __builtin_cpu_supports("bmi2");
    if (name == "avx512f") return __builtin_cpu_supports("avx512f");
    if (name == "avx512vl") return __builtin_cpu_supports("avx512vl");
    if (name == "avx512bw") return __builtin_cpu_supports("avx512bw");
    if (name == "avx512dq") return __builtin_cpu_supports("avx512dq");
#endif
    (void)name;
    return true;
}
} // namespace

std::string missing_cpu_features() {
#if defined(__x86_64__)
    __builtin_cpu_init(); // we may run before libgcc's own constructor has filled the model
#endif
    std::vector<std::string> faked;
    if (const char* f = std::getenv("CHUTEFLOW_FAKE_CPU_LACKS")) {
        std::istringstream in(f);
        for (std::string w; in >> w;) faked.push_back(w);
    }
    std::string missing;
    for (std::size_t k = 0; k < kTargetFeatureCount; ++k) {
        if (!kTargetFeatures[k].needed) continue;
        const std::string name = kTargetFeatures[k].name;
        bool lacks = !cpu_has(name);
        for (const auto& w : faked) lacks = lacks || w == name;
        if (lacks) missing += (missing.empty() ? "" : " ") + name;
    }
    return missing;
}

namespace {
// Before main and before the other files' static initialisers (which the target ISA's code
// may run): one line and exit 4 when this CPU cannot run the build.
__attribute__((constructor(101))) void refuse_unsupported_cpu() {
    const std::string missing = missing_cpu_features();
    if (missing.empty()) return;
    std::fprintf(stderr,
                 "chuteflow: error: this CPU lacks %s, which this build needs (built for %s); "
                 "rebuild on this machine or with -DCHUTEFLOW_ARCH=x86-64-v3\n",
                 missing.c_str(), kTargetArch);
    std::_Exit(4);
}
} // namespace

} // namespace chuteflow::cli
