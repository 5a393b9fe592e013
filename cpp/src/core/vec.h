// Small value types for vectors (pbrt-v4 style): no heap, no virtuals.
#pragma once
#include <cmath>

namespace furrow {

template <class T>
struct V2 {
  T x = 0, y = 0;
  constexpr V2() = default;
  constexpr V2(T x_, T y_) : x(x_), y(y_) {}
  template <class U>
  constexpr explicit V2(const V2<U>& o) : x(T(o.x)), y(T(o.y)) {}
  constexpr V2 operator+(const V2& o) const { return {x + o.x, y + o.y}; }
  constexpr V2 operator-(const V2& o) const { return {x - o.x, y - o.y}; }
  constexpr V2 operator-() const { return {-x, -y}; }
  constexpr V2 operator*(T s) const { return {x * s, y * s}; }
  V2& operator+=(const V2& o) { x += o.x; y += o.y; return *this; }
};

template <class T>
struct V3 {
  T x = 0, y = 0, z = 0;
  constexpr V3() = default;
  constexpr V3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  template <class U>
  constexpr explicit V3(const V3<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)) {}
  constexpr V3 operator+(const V3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr V3 operator-() const { return {-x, -y, -z}; }
  constexpr V3 operator*(T s) const { return {x * s, y * s, z * s}; }
  constexpr V3 operator*(const V3& o) const { return {x * o.x, y * o.y, z * o.z}; }
  constexpr V3 operator/(T s) const { return {x / s, y / s, z / s}; }
  V3& operator+=(const V3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  V3& operator*=(T s) { x *= s; y *= s; z *= s; return *this; }
  constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

template <class T> constexpr T dot(const V2<T>& a, const V2<T>& b) { return a.x * b.x + a.y * b.y; }
template <class T> constexpr T cross(const V2<T>& a, const V2<T>& b) { return a.x * b.y - a.y * b.x; }
template <class T> constexpr T dot(const V3<T>& a, const V3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> constexpr V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> inline T length(const V3<T>& a) { return std::sqrt(dot(a, a)); }
template <class T> inline T length(const V2<T>& a) { return std::sqrt(dot(a, a)); }
template <class T> inline V3<T> normalize(const V3<T>& a) {
  T l = length(a);
  return l > T(0) ? a / l : V3<T>{};
}
template <class T> inline V2<T> normalize(const V2<T>& a) {
  T l = length(a);
  return l > T(0) ? a * (T(1) / l) : V2<T>{};
}
template <class T> constexpr V3<T> lerp(T t, const V3<T>& a, const V3<T>& b) { return a * (T(1) - t) + b * t; }

using Vec2f = V2<float>;
using Vec2d = V2<double>;
using Vec3f = V3<float>;
using Vec3d = V3<double>;
using Rgb = V3<float>;

// Column-major-free 4x4 affine transform: rows of a row-vector matrix as USD
// stores them (p' = p * M), i.e. translation in the last row.
struct Xform {
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  Vec3d point(const Vec3d& p) const {
    return {p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0] + m[3][0],
            p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1] + m[3][1],
            p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2] + m[3][2]};
  }
  Vec3d vector(const Vec3d& v) const {
    return {v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
            v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
            v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2]};
  }
};

constexpr double kPi = 3.14159265358979323846;

}  // namespace furrow
