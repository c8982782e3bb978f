// Four floats at a time, for loops that weigh every candidate branch-free
// (the school's neighbour loops): GCC's vector extensions, which are SSE's
// registers on x86-64 and NEON's on arm64, with IEEE arithmetic lane by lane,
// so a lane's result is the scalar loop's, bit for bit. A comparison gives a
// mask lane per lane (all ones or zero); `pick(mask, a, b)` chooses by it.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace finray::lanes {

constexpr std::size_t kWidth = 4;
// n rounded up to whole lanes.
constexpr std::size_t whole(std::size_t n) { return (n + kWidth - 1) / kWidth * kWidth; }
using Floats = float __attribute__((vector_size(16)));
using Mask = int __attribute__((vector_size(16)));

inline Floats load(const float* p) {
  Floats v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline Floats splat(float x) { return Floats{x, x, x, x}; }
inline Floats pick(Mask m, Floats a, Floats b) { return m ? a : b; }
inline Floats max(Floats a, Floats b) { return a > b ? a : b; }
inline Floats min(Floats a, Floats b) { return a < b ? a : b; }
inline Floats clamp01(Floats x) { return max(min(x, splat(1.0f)), Floats{}); }
// The correctly rounded square root of each lane.
inline Floats sqrt(Floats v) {
#if defined(__SSE2__)
  return _mm_sqrt_ps(v);
#else
  for (std::size_t l = 0; l < kWidth; ++l) v[l] = std::sqrt(v[l]);
  return v;
#endif
}
inline float sum(Floats v) { return (v[0] + v[1]) + (v[2] + v[3]); }
// The mask's lanes as bits, lane l at bit l.
inline unsigned bits(Mask m) {
#if defined(__SSE2__)
  return unsigned(_mm_movemask_ps(__m128(m)));
#else
  return unsigned(m[0] & 1) | unsigned(m[1] & 1) << 1 | unsigned(m[2] & 1) << 2 | unsigned(m[3] & 1) << 3;
#endif
}
inline bool any(Mask m) { return bits(m) != 0; }
// Calls f(l) for each lane l of the mask that is set, in order.
template <class F>
void for_each_set(Mask m, F&& f) {
  for (unsigned b = bits(m); b != 0; b &= b - 1) f(std::size_t(std::countr_zero(b)));
}

}  // namespace finray::lanes
