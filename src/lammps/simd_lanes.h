#pragma once
// The number types of the physics' templates and their arithmetic: double, and where the
// compiler has vector extensions Double4 / Double8 (four / eight pairs or atoms, one per
// lane, for the pair style's AVX2 and AVX-512 loops). Each lane does the operations of
// the double version in the same order, so the numbers are the same bit for bit.
//
// Included by lubrication_resistance.h ahead of the physics: the vector types are
// built-in types, which argument-dependent lookup does not reach, so their overloads of
// mul_add, log_positive, ... must be declared before the templates that call them.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

// The per-pair functions run for every close pair at every step: force inlining into the
// pair style's loops (GCC and Clang at -O2 do not always inline them on their own).
#if defined(__GNUC__)
#define RHEO_LUBRICATION_INLINE inline __attribute__((always_inline))
#else
#define RHEO_LUBRICATION_INLINE inline
#endif

namespace rheo::lubrication {

#if defined(__GNUC__) && defined(__x86_64__)
// Four pairs per AVX2 register: the pair style compiles those loops for AVX2 and FMA and
// uses them when the CPU has both.
#define RHEO_LUBRICATION_LANES 1
// Passed by value only between inlined functions of the AVX2 loop: the ABI note about
// 32-byte vectors without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Double4 __attribute__((vector_size(32)));
typedef std::uint64_t Bits4 __attribute__((vector_size(32)));
#if !defined(__clang__)
// Eight pairs per AVX-512 register (GCC only: the mask helpers below use its target
// pragmas), where the CPU has avx512f, dq and vl.
#define RHEO_LUBRICATION_LANES8 1
typedef double Double8 __attribute__((vector_size(64)));
typedef std::uint64_t Bits8 __attribute__((vector_size(64)));
typedef long long Mask8 __attribute__((vector_size(64)));    // comparisons, signed shift
#endif
#endif

// a * b + c and a * b - c rounded once (fused multiply-add), written out wherever the
// formulas have that shape. The compiler's own contraction stays off
// (-ffp-contract=off for the pair style's sources), so every path (double, four and
// eight lanes) rounds at the same places: the same numbers bit for bit. The double
// version is a libm call where the CPU target lacks FMA (the reference loops) and one
// instruction in the vector loops.
RHEO_LUBRICATION_INLINE double mul_add(double a, double b, double c) { return __builtin_fma(a, b, c); }
RHEO_LUBRICATION_INLINE double mul_sub(double a, double b, double c) { return __builtin_fma(a, b, -c); }
// A constant in every lane (the double version: itself).
template <class R> RHEO_LUBRICATION_INLINE R splat(double v) { return v; }
#if defined(RHEO_LUBRICATION_LANES)
template <> RHEO_LUBRICATION_INLINE Double4 splat<Double4>(double v) { return Double4{v, v, v, v}; }
#if !defined(__clang__)
// The FMA builtins exist only for FMA targets: declared so here (not always_inline, as
// any_lane below) and inlined into the AVX2 loops, which are compiled for AVX2 and FMA.
#pragma GCC push_options
#pragma GCC target("avx2,fma")
inline Double4 mul_add(Double4 a, Double4 b, Double4 c) { return __builtin_ia32_vfmaddpd256(a, b, c); }
inline Double4 mul_sub(Double4 a, Double4 b, Double4 c) { return __builtin_ia32_vfmsubpd256(a, b, c); }
#pragma GCC pop_options
#else
RHEO_LUBRICATION_INLINE Double4 mul_add(Double4 a, Double4 b, Double4 c) {
  return Double4{mul_add(a[0], b[0], c[0]), mul_add(a[1], b[1], c[1]), mul_add(a[2], b[2], c[2]),
                 mul_add(a[3], b[3], c[3])};
}
RHEO_LUBRICATION_INLINE Double4 mul_sub(Double4 a, Double4 b, Double4 c) { return mul_add(a, b, -c); }
#endif
#endif
#if defined(RHEO_LUBRICATION_LANES8)
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl")
inline Double8 mul_add(Double8 a, Double8 b, Double8 c) { return __builtin_ia32_vfmaddpd512_mask(a, b, c, 0xff, 4); }
inline Double8 mul_sub(Double8 a, Double8 b, Double8 c) { return __builtin_ia32_vfmsubpd512_mask(a, b, c, 0xff, 4); }
#pragma GCC pop_options
#endif

// Natural logarithm of a positive normal number, for the ln h of every close pair:
// inline, because a libm call in the pair loop clobbers every vector register around it.
// x = 2^k m with m in [sqrt(1/2), sqrt(2)) read from the bits of x;
// ln m = 2 atanh(s) = 2 s (1 + s^2/3 + s^4/5 + ...), s = (m - 1)/(m + 1), summed to
// s^17: |s| <= 3 - 2 sqrt(2), so the truncation is < 1e-15 relative to ln m, and k ln 2
// and ln m never cancel by more than a factor 3. Zero, negative, subnormal, infinite and
// NaN arguments go to std::log. Tested against std::log (test_lubrication_resistance).
template <class R> RHEO_LUBRICATION_INLINE R log_of_reduced(R m, R k) {
  const R s = (m - 1.0) / (m + 1.0);    // m - 1 is exact
  const R z = s * s;
  // Estrin's scheme (pairs of terms, then z^2 and z^4), not Horner's: the eight
  // dependent multiply-adds were the pair loop's longest latency chain.
  const R z2 = z * z;
  const R z4 = z2 * z2;
#define RHEO_C(v) splat<R>(v)
  const R q0 = mul_add(z, RHEO_C(1.0 / 3), RHEO_C(1.0)), q1 = mul_add(z, RHEO_C(1.0 / 7), RHEO_C(1.0 / 5));
  const R q2 = mul_add(z, RHEO_C(1.0 / 11), RHEO_C(1.0 / 9)), q3 = mul_add(z, RHEO_C(1.0 / 15), RHEO_C(1.0 / 13));
  const R r0 = mul_add(z2, q1, q0), r1 = mul_add(z2, q3, q2);
  const R p = mul_add(z4, mul_add(z4, RHEO_C(1.0 / 17), r1), r0);
  constexpr double ln2 = 0.693147180559945309417;
  return mul_add(k, RHEO_C(ln2), (s + s) * p);    // k ln 2 unrounded
#undef RHEO_C
}

RHEO_LUBRICATION_INLINE double log_positive(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // Positive, normal and finite: biased exponent in [1, 2046] and sign bit 0.
  if (bits - 0x0010000000000000ULL >= 0x7fe0000000000000ULL) return std::log(x);
  // Subtracting the bits of sqrt(1/2) leaves k in the exponent field (arithmetic shift);
  // removing k from x's exponent leaves m.
  const std::uint64_t t = bits - 0x3fe6a09e667f3bcdULL;
  const std::int64_t k = static_cast<std::int64_t>(t) >> 52;
  const std::uint64_t m_bits = bits - (t & 0xfff0000000000000ULL);
  double m;
  std::memcpy(&m, &m_bits, sizeof m);
  return log_of_reduced(m, static_cast<double>(k));
}

#if defined(RHEO_LUBRICATION_LANES)
#if !defined(__clang__)
// Whether any lane of a comparison is true, in one vmovmskpd rather than four lane
// extractions. The builtin exists only for AVX targets: declared so here, not
// always_inline (GCC refuses that into the default-target templates), and inlined into
// the AVX2 loops that reach it.
#pragma GCC push_options
#pragma GCC target("avx2")
template <class M> inline bool any_lane(M mask) {
  return __builtin_ia32_movmskpd256(reinterpret_cast<Double4>(mask)) != 0;
}
template <class M> inline bool all_lanes(M mask) {
  return __builtin_ia32_movmskpd256(reinterpret_cast<Double4>(mask)) == 0xf;
}
#pragma GCC pop_options
#else
template <class M> RHEO_LUBRICATION_INLINE bool any_lane(M m) { return m[0] | m[1] | m[2] | m[3]; }
template <class M> RHEO_LUBRICATION_INLINE bool all_lanes(M m) { return m[0] & m[1] & m[2] & m[3]; }
#endif
// Four lanes: the same bits and operations; k is converted through 2^52 + k + 2048
// (exact, as the cast above), there being no vector 64-bit arithmetic shift or
// integer-to-double conversion before AVX-512. The range test is the same set, positive
// normal and finite, tested by two floating-point comparisons (NaN fails both): AVX2 has
// no unsigned 64-bit comparison.
RHEO_LUBRICATION_INLINE Double4 log_positive(Double4 x) {
  const Bits4 bits = reinterpret_cast<Bits4>(x);
  const auto inside = (x >= Double4{DBL_MIN, DBL_MIN, DBL_MIN, DBL_MIN}) &
                      (x <= Double4{DBL_MAX, DBL_MAX, DBL_MAX, DBL_MAX});
  if (!all_lanes(inside))
    return Double4{log_positive(x[0]), log_positive(x[1]), log_positive(x[2]), log_positive(x[3])};
  const Bits4 t = bits - 0x3fe6a09e667f3bcdULL;
  const Bits4 m_bits = bits - (t & 0xfff0000000000000ULL);
  const Bits4 k_biased = ((t + (0x800ULL << 52)) >> 52) | 0x4330000000000000ULL;
  const Double4 k = reinterpret_cast<Double4>(k_biased) - (4503599627370496.0 + 2048.0);
  return log_of_reduced(reinterpret_cast<Double4>(m_bits), k);
}
#endif

#if defined(RHEO_LUBRICATION_LANES8)
// Eight-lane comparisons into a mask register (vcmppd), one bit per lane, and the larger
// of two (vmaxpd: a > b ? a : b, NaN and zeros included): GCC compiles the generic
// vector comparisons and ?: of 512-bit vectors lane by lane. Not always_inline, as
// any_lane above: inlined into the AVX-512 loops that reach them.
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl")
inline int less_lanes8(Double8 a, Double8 b) { return __builtin_ia32_cmppd512_mask(a, b, 0x11, 0xff, 4); }
inline int at_most_lanes8(Double8 a, Double8 b) { return __builtin_ia32_cmppd512_mask(a, b, 0x12, 0xff, 4); }
inline Double8 larger_lanes8(Double8 a, Double8 b) { return __builtin_ia32_maxpd512_mask(a, b, a, 0xff, 4); }
// v in every lane, -0.0 included (Double8{} + v would make it +0.0), by one vbroadcastsd
// (GCC builds Double8{v, v, ...} in the pair loop by eight masked broadcasts).
typedef double Two __attribute__((vector_size(16)));    // the broadcast's source
inline Double8 broadcast8(double v) { return __builtin_ia32_broadcastsd512(Two{v, v}, Double8{}, 0xff); }
#pragma GCC pop_options
template <> RHEO_LUBRICATION_INLINE Double8 splat<Double8>(double v) { return broadcast8(v); }
// Eight lanes: the same bits and operations. AVX-512 has the 64-bit arithmetic shift
// (vpsraq) and the integer-to-double conversion (vcvtqq2pd, exact for k): the scalar
// version's own steps.
RHEO_LUBRICATION_INLINE Double8 log_positive(Double8 x) {
  const Bits8 bits = reinterpret_cast<Bits8>(x);
  const Double8 lo = broadcast8(DBL_MIN), hi = broadcast8(DBL_MAX);
  if ((at_most_lanes8(lo, x) & at_most_lanes8(x, hi)) != 0xff) {
    Double8 y;
    for (int lane = 0; lane < 8; lane++) y[lane] = log_positive(x[lane]);
    return y;
  }
  const Bits8 t = bits - 0x3fe6a09e667f3bcdULL;
  const Bits8 m_bits = bits - (t & 0xfff0000000000000ULL);
  const Double8 k = __builtin_convertvector(reinterpret_cast<Mask8>(t) >> 52, Double8);
  return log_of_reduced(reinterpret_cast<Double8>(m_bits), k);
}
#endif

// The larger of a and b (a > b ? a : b), in every lane.
RHEO_LUBRICATION_INLINE double larger(double a, double b) { return a > b ? a : b; }
#if defined(RHEO_LUBRICATION_LANES)
RHEO_LUBRICATION_INLINE Double4 larger(Double4 a, double b) {
  const Double4 bb{b, b, b, b};
  return a > bb ? a : bb;
}
#endif
#if defined(RHEO_LUBRICATION_LANES8)
RHEO_LUBRICATION_INLINE Double8 larger(Double8 a, double b) {
  return larger_lanes8(a, broadcast8(b));
}
#endif

}  // namespace rheo::lubrication
