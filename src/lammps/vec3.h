#pragma once
// A 3-vector of numbers R: double, or the vector types of simd_lanes.h (one pair or atom
// per lane), with the few operations the physics needs.
#include <cmath>

namespace rheo::lubrication {

template <class R> struct Vec3T {
  R x{}, y{}, z{};
};
using Vec3 = Vec3T<double>;

template <class R> Vec3T<R> operator+(Vec3T<R> a, Vec3T<R> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class R> Vec3T<R> operator-(Vec3T<R> a, Vec3T<R> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class R> Vec3T<R> operator-(Vec3T<R> a) { return {-a.x, -a.y, -a.z}; }
template <class R> Vec3T<R> operator*(R s, Vec3T<R> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class R> R dot(Vec3T<R> a, Vec3T<R> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class R> Vec3T<R> cross(Vec3T<R> a, Vec3T<R> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

}  // namespace rheo::lubrication
