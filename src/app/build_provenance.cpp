#include "app/build_provenance.hpp"

#include "provenance_values.hpp"

#include <fmt/format.h>

namespace chuteflow::app {

namespace {
// The instruction set the compiler targeted, from its predefined macros.
std::string target_isa() {
    std::string isa;
#if defined(__x86_64__)
    isa = "x86-64";
#if defined(__AVX512F__)
    isa += " AVX-512F";
#elif defined(__AVX2__)
    isa += " AVX2";
#elif defined(__AVX__)
    isa += " AVX";
#elif defined(__SSE4_2__)
    isa += " SSE4.2";
#else
    isa += " SSE2";
#endif
#if defined(__FMA__)
    isa += " FMA";
#endif
#elif defined(__aarch64__)
    isa = "aarch64";
#else
    isa = "unknown";
#endif
    return isa;
}
} // namespace

const Provenance& build_provenance() {
    static const Provenance p{CHUTEFLOW_VERSION, CHUTEFLOW_COMMIT, CHUTEFLOW_COMPILER,
                              CHUTEFLOW_FLAGS, target_isa()};
    return p;
}

std::string provenance_text() {
    const Provenance& p = build_provenance();
    return fmt::format("chuteflow {} (commit {})\ncompiler: {}\nflags: {}\nISA: {}\n", p.version,
                       p.commit, p.compiler, p.flags, p.isa);
}

} // namespace chuteflow::app
