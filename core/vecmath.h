// Small value types shared by every layer: vectors, an orthonormal frame, and
// the operations on them. Header-only; no dependency beyond the standard library.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace finray {

struct Vec2f {
  float x = 0, y = 0;
};

// Three-component vector. Vec3f (float) is the mesh and rendering type;
// Vec3d (double) carries the geometry that must hold 1e-6 relative accuracy
// (curve evaluation, closest points, distance preservation).
template <class T>
struct Vec3 {
  T x = 0, y = 0, z = 0;

  constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};
using Vec3f = Vec3<float>;
using Vec3d = Vec3<double>;

// The scalar parameters take std::type_identity_t so that `v * 2` or
// `v * 0.5` deduce T from the vector alone.
template <class T>
using Scalar = std::type_identity_t<T>;

template <class T>
constexpr Vec3<T> operator+(Vec3<T> a, Vec3<T> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
constexpr Vec3<T> operator-(Vec3<T> a, Vec3<T> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
constexpr Vec3<T> operator-(Vec3<T> a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
constexpr Vec3<T> operator*(Vec3<T> a, Vec3<T> b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <class T>
constexpr Vec3<T> operator*(Vec3<T> a, Scalar<T> s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
constexpr Vec3<T> operator*(Scalar<T> s, Vec3<T> a) {
  return a * s;
}
template <class T>
constexpr Vec3<T> operator/(Vec3<T> a, Scalar<T> s) {
  return a * (T(1) / s);
}
template <class T>
constexpr Vec3<T>& operator+=(Vec3<T>& a, Vec3<T> b) {
  return a = a + b;
}
template <class T>
constexpr Vec3<T>& operator-=(Vec3<T>& a, Vec3<T> b) {
  return a = a - b;
}
template <class T>
constexpr Vec3<T>& operator*=(Vec3<T>& a, Vec3<T> b) {
  return a = a * b;
}
template <class T>
constexpr Vec3<T>& operator*=(Vec3<T>& a, Scalar<T> s) {
  return a = a * s;
}
template <class T>
constexpr bool operator==(Vec3<T> a, Vec3<T> b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

template <class T>
constexpr T dot(Vec3<T> a, Vec3<T> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T length(Vec3<T> a) {
  return std::sqrt(dot(a, a));
}
template <class T>
T distance(Vec3<T> a, Vec3<T> b) {
  return length(a - b);
}
// Unit vector along a; the zero vector stays zero rather than becoming NaN.
template <class T>
Vec3<T> normalize(Vec3<T> a) {
  const T l = length(a);
  return l > 0 ? a / l : Vec3<T>{};
}
template <class T>
constexpr Vec3<T> lerp(Vec3<T> a, Vec3<T> b, Scalar<T> t) {
  return a * (1 - t) + b * t;
}
constexpr float lerp(float a, float b, float t) { return a * (1 - t) + b * t; }
constexpr double lerp(double a, double b, double t) { return a * (1 - t) + b * t; }
template <class T>
Vec3<T> min(Vec3<T> a, Vec3<T> b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
template <class T>
Vec3<T> max(Vec3<T> a, Vec3<T> b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
template <class T>
constexpr T max_component(Vec3<T> a) {
  return std::max(a.x, std::max(a.y, a.z));
}
template <class T>
bool isfinite(Vec3<T> a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
constexpr float clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
template <class T>
constexpr T smoothstep(T e0, T e1, T x) {
  const T t = std::clamp((x - e0) / (e1 - e0), T(0), T(1));
  return t * t * (3 - 2 * t);
}

// Rec. 709 luminance of a linear RGB colour.
constexpr float luminance(Vec3f c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

inline constexpr float kPi = 3.14159265358979323846f;
constexpr float radians(float deg) { return deg * (kPi / 180.0f); }

constexpr Vec3d to_double(Vec3f a) { return {a.x, a.y, a.z}; }
constexpr Vec3f to_float(Vec3d a) { return {float(a.x), float(a.y), float(a.z)}; }

// Right-handed orthonormal frame. In a control axis e1 is the curve tangent and
// e2, e3 span the cross-section (docs/method.md §2: Σ(M(t); e1, e2, e3)).
struct Frame {
  Vec3d e1 = {1, 0, 0};
  Vec3d e2 = {0, 1, 0};
  Vec3d e3 = {0, 0, 1};
};

// Coordinates of p in the frame's basis, and back.
constexpr Vec3d to_local(const Frame& f, Vec3d p) { return {dot(p, f.e1), dot(p, f.e2), dot(p, f.e3)}; }
constexpr Vec3d from_local(const Frame& f, Vec3d c) { return f.e1 * c.x + f.e2 * c.y + f.e3 * c.z; }

// Any unit vector perpendicular to the unit vector n (Duff et al. 2017,
// "Building an orthonormal basis, revisited", JCGT 6(1)).
inline void make_basis(Vec3f n, Vec3f& t, Vec3f& b) {
  float sign = std::copysign(1.0f, n.z);
  float a = -1.0f / (sign + n.z);
  float c = n.x * n.y * a;
  t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

// The unit direction i refracted through the unit normal n (dot(n, i) < 0),
// eta the index of refraction it leaves over the one it enters (Snell's
// law); false at total internal reflection.
inline bool refract(Vec3f i, Vec3f n, float eta, Vec3f& t) {
  const float cos_i = -dot(n, i);
  const float sin2_t = eta * eta * std::max(0.0f, 1 - cos_i * cos_i);
  if (sin2_t >= 1) return false;
  t = i * eta + n * (eta * cos_i - std::sqrt(1 - sin2_t));
  return true;
}

}  // namespace finray
