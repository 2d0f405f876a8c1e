#pragma once
// From two bodies' states to a contact's kinematics and load: the physics of the three kinds
// of contact, shared by the engine's loops (which decide which pairs to visit, in which
// order, and where the reactions go) and the reference stepper. A law (core/contact_law.hpp)
// then turns the kinematics into the load. Each function is called for a closed contact
// only (the caller has tested the distance), with the separation already minimum-imaged.
#include "core/contact_law.hpp"
#include "core/vec3.hpp"

namespace chuteflow::core {

// Grains i and j, separation d = x_i - x_j of length r < r_i + r_j: the normal points from j
// to i and the relative velocity is that of i's contact point against j's. T: a double, or a
// pack of contacts (core/lanes.hpp).
template <class T>
inline ContactKinematicsT<T> grain_pair_kinematics(Vec3T<T> d, T r, T ri, T rj, Vec3T<T> vi,
                                                   Vec3T<T> wi, Vec3T<T> vj, Vec3T<T> wj, T mi,
                                                   T mj) {
    const T contact = ri + rj;
    const Vec3T<T> nrm = (1.0 / r) * d;
    const Vec3T<T> wsum = ri * wi + rj * wj;
    const Vec3T<T> vrel = vi - vj - cross(wsum, nrm);
    return {nrm, contact - r, vrel, mi * mj / (mi + mj), ri * rj / contact, wi - wj};
}
template <class Law>
inline ContactLoad grain_pair_load(const Law& law, Vec3 d, double r, double ri, double rj, Vec3 vi,
                                   Vec3 wi, Vec3 vj, Vec3 wj, double mi, double mj,
                                   LawHistory<Law>& history) {
    return law.apply(grain_pair_kinematics<double>(d, r, ri, rj, vi, wi, vj, wj, mi, mj), history);
}

// A grain of radius r at `distance` < r from a flat wall of unit normal `normal` (into the
// channel); the wall is immovable (m_eff = m, R* = r).
template <class Law>
inline ContactLoad plane_load(const Law& law, Vec3 normal, double distance, double r, Vec3 v,
                              Vec3 w, double m, LawHistory<Law>& history) {
    const Vec3 vrel = v - r * cross(w, normal);
    return law.apply({normal, r - distance, vrel, m, r, w}, history);
}

// A grain of radius r against a glued sphere of radius rb, separation d (grain minus glued
// centre) of length dist < r + rb; the glued sphere is immovable.
template <class Law>
inline ContactLoad glued_sphere_load(const Law& law, Vec3 d, double dist, double r, double rb,
                                     Vec3 v, Vec3 w, double m, LawHistory<Law>& history) {
    const double reach = r + rb;
    const Vec3 nrm = (1.0 / dist) * d;
    const Vec3 vrel = v - r * cross(w, nrm);
    return law.apply({nrm, reach - dist, vrel, m, r * rb / reach, w}, history);
}

} // namespace chuteflow::core
