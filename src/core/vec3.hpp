#pragma once
// A minimal 3-vector for the per-contact arithmetic. Particle storage is structure of
// arrays (see particles.hpp); Vec3 only lives in registers inside kernels.
//
// The components are of type T: a double, or a pack of doubles (core/lanes.hpp) when the
// grain-grain loop evaluates a law on several contacts at once. The same expressions serve
// both, operation for operation, so that a contact's load is bitwise the same in a lane as
// in a scalar evaluation (floating-point contraction is off, see CMakeLists.txt).
#include <cmath>
#include <type_traits>

namespace chuteflow::core {

template <class T>
struct Vec3T {
    T x = 0, y = 0, z = 0;
};
using Vec3 = Vec3T<double>;

template <class T>
inline Vec3T<T> operator+(Vec3T<T> a, Vec3T<T> b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
inline Vec3T<T> operator-(Vec3T<T> a, Vec3T<T> b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
inline Vec3T<T> operator-(Vec3T<T> a) {
    return {-a.x, -a.y, -a.z};
}
// The scalar is deduced from the vector (a double multiplies a pack's every lane).
template <class T>
inline Vec3T<T> operator*(std::type_identity_t<T> s, Vec3T<T> a) {
    return {s * a.x, s * a.y, s * a.z};
}
template <class T>
inline Vec3T<T>& operator+=(Vec3T<T>& a, Vec3T<T> b) {
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    return a;
}
template <class T>
inline T dot(Vec3T<T> a, Vec3T<T> b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
inline Vec3T<T> cross(Vec3T<T> a, Vec3T<T> b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
inline T norm2(Vec3T<T> a) {
    return dot(a, a);
}
inline double norm(Vec3 a) {
    return std::sqrt(dot(a, a));
}

} // namespace chuteflow::core
