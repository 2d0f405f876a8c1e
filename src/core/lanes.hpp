#pragma once
// Packs of doubles for the grain-grain law: `Lanes` holds as many doubles as the build's ISA
// fits in a register (8 with AVX-512, 4 with AVX2, 2 with SSE2; chosen at build by
// CHUTEFLOW_ARCH), from the standard library's data-parallel types (<experimental/simd>,
// Parallelism TS 2). A law written once over T (double or Lanes) uses the helpers below for
// its branches, so that both evaluations take the same operations: `choose` picks per lane,
// where the scalar code would branch, after both sides were computed.
#include "core/vec3.hpp"

#include <experimental/simd>

namespace chuteflow::core {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;

// a where m holds, else b.
inline double choose(bool m, double a, double b) {
    return m ? a : b;
}
template <class Abi>
inline stdx::simd<double, Abi> choose(typename stdx::simd<double, Abi>::mask_type m,
                                      stdx::simd<double, Abi> a, stdx::simd<double, Abi> b) {
    where(m, b) = a;
    return b;
}
template <class M, class T>
inline Vec3T<T> choose(M m, Vec3T<T> a, Vec3T<T> b) {
    return {choose(m, a.x, b.x), choose(m, a.y, b.y), choose(m, a.z, b.z)};
}

// The square root of a double or of each lane.
inline double root(double a) {
    return std::sqrt(a);
}
// GCC 12's AVX-512 square root starts from _mm512_undefined_pd(), which -W(maybe-)uninitialized
// reports wherever it is inlined (GCC bug 105593, fixed in GCC 13); this call is on every such
// inlining path.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
template <class Abi>
inline stdx::simd<double, Abi> root(stdx::simd<double, Abi> a) {
    return stdx::sqrt(a);
}
#pragma GCC diagnostic pop

} // namespace chuteflow::core
