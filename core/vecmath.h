// Small value types shared by every layer: vectors, an orthonormal frame, and
// the operations on them. Header-only; no dependency beyond the standard library.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace finray {

struct Vec2f {
  float x = 0, y = 0;
};

struct Vec3f {
  float x = 0, y = 0, z = 0;

  constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

constexpr Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3f operator*(Vec3f a, Vec3f b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
constexpr Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
constexpr Vec3f operator*(float s, Vec3f a) { return a * s; }
constexpr Vec3f operator/(Vec3f a, float s) { return a * (1.0f / s); }
constexpr Vec3f& operator+=(Vec3f& a, Vec3f b) { return a = a + b; }
constexpr Vec3f& operator-=(Vec3f& a, Vec3f b) { return a = a - b; }
constexpr Vec3f& operator*=(Vec3f& a, Vec3f b) { return a = a * b; }
constexpr Vec3f& operator*=(Vec3f& a, float s) { return a = a * s; }
constexpr bool operator==(Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

constexpr float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
inline float distance(Vec3f a, Vec3f b) { return length(a - b); }
// Unit vector along a; the zero vector stays zero rather than becoming NaN.
inline Vec3f normalize(Vec3f a) {
  float l = length(a);
  return l > 0 ? a / l : Vec3f{};
}
constexpr Vec3f lerp(Vec3f a, Vec3f b, float t) { return a * (1 - t) + b * t; }
constexpr float lerp(float a, float b, float t) { return a * (1 - t) + b * t; }
inline Vec3f min(Vec3f a, Vec3f b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3f max(Vec3f a, Vec3f b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
constexpr float max_component(Vec3f a) { return std::max(a.x, std::max(a.y, a.z)); }
inline bool isfinite(Vec3f a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
constexpr float clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
constexpr float smoothstep(float e0, float e1, float x) {
  float t = clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

inline constexpr float kPi = 3.14159265358979323846f;
constexpr float radians(float deg) { return deg * (kPi / 180.0f); }

// Double-precision vector, for the geometry that must hold 1e-6 relative
// accuracy (curve evaluation, closest points, distance preservation).
struct Vec3d {
  double x = 0, y = 0, z = 0;
};
constexpr Vec3d operator+(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3d operator-(Vec3d a, Vec3d b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3d operator-(Vec3d a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3d operator*(Vec3d a, double s) { return {a.x * s, a.y * s, a.z * s}; }
constexpr Vec3d operator*(double s, Vec3d a) { return a * s; }
constexpr Vec3d operator/(Vec3d a, double s) { return a * (1.0 / s); }
constexpr Vec3d& operator+=(Vec3d& a, Vec3d b) { return a = a + b; }
constexpr double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3d cross(Vec3d a, Vec3d b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3d a) { return std::sqrt(dot(a, a)); }
inline double distance(Vec3d a, Vec3d b) { return length(a - b); }
inline Vec3d normalize(Vec3d a) {
  double l = length(a);
  return l > 0 ? a / l : Vec3d{};
}
constexpr Vec3d lerp(Vec3d a, Vec3d b, double t) { return a * (1 - t) + b * t; }
constexpr Vec3d to_double(Vec3f a) { return {a.x, a.y, a.z}; }
constexpr Vec3f to_float(Vec3d a) { return {float(a.x), float(a.y), float(a.z)}; }

// Right-handed orthonormal frame. In a control axis e1 is the curve tangent and
// e2, e3 span the cross-section (method.md §2: Σ(M(t); e1, e2, e3)).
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

}  // namespace finray
