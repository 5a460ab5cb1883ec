#pragma once
// Lubrication and Stokes-drag resistance of spheres in a viscous fluid: the physics of
// pair_style lubricate/bmpoly, written without LAMMPS types so that it can be tested alone.
//
// Pair terms are the leading singular terms of Jeffrey & Onishi (1984) for two unequal
// spheres, assembled as in Ball & Melrose (1997): they act on the particles' own relative
// motion, so a pair moving rigidly feels no translation force. See docs/physics.md and
// ../shared/reference/physics.md §2 for the formulas and their normalisation.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

// The per-pair functions run for every close pair at every step: force inlining into the
// pair style's loop (GCC/Clang at -O2 do not always inline them on their own).
#if defined(__GNUC__)
#define RHEO_LUBRICATION_INLINE inline __attribute__((always_inline))
#else
#define RHEO_LUBRICATION_INLINE inline
#endif

namespace rheo::lubrication {

// The per-pair functions are templates on the number type R: double, or Double4 / Double8
// (four / eight pairs, one per lane) for the pair style's loops. Each lane does the
// operations of the double version in the same order, so the numbers are the same bit
// for bit.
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

#if defined(__GNUC__) && defined(__x86_64__)
// Four pairs per AVX2 register: the pair style compiles that loop for AVX2 (no FMA, so
// no contraction) and uses it when the CPU has it.
#define RHEO_LUBRICATION_LANES 1
// Passed by value only between inlined functions of the AVX2 loop: the ABI note about
// 32-byte vectors without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Double4 __attribute__((vector_size(32)));
typedef std::uint64_t Bits4 __attribute__((vector_size(32)));
#if !defined(__clang__)
// Eight pairs per AVX-512 register (GCC only: the mask helpers below use its target
// pragmas), where the CPU has avx512f, dq and vl. AVX-512 has FMA: the pair style's
// source is compiled with -ffp-contract=off, so a * b + c stays two roundings, as in
// the double loop.
#define RHEO_LUBRICATION_LANES8 1
typedef double Double8 __attribute__((vector_size(64)));
typedef std::uint64_t Bits8 __attribute__((vector_size(64)));
typedef long long Mask8 __attribute__((vector_size(64)));    // comparisons, signed shift
#endif
#endif

// a * b + c and a * b - c rounded once (fused multiply-add), written out wherever the
// formulas have that shape. The compiler's own contraction stays off
// (-ffp-contract=off), so every path (double, four and eight lanes) rounds at the same
// places: the same numbers bit for bit. Fused, the close-pair loop retires ~8 % fewer
// instructions. The double version is a libm call where the CPU target lacks FMA (the
// double loops, on a CPU without AVX2 and FMA) and one instruction in the vector loops.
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
// inline, because a libm call in the pair loop clobbers every vector register around it,
// and about 35 instructions. x = 2^k m with m in [sqrt(1/2), sqrt(2)) read from the bits
// of x; ln m = 2 atanh(s) = 2 s (1 + s^2/3 + s^4/5 + ...), s = (m - 1)/(m + 1), summed to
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
// no unsigned 64-bit comparison, which took 14 instructions.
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
// of two (vmaxpd: a > b ? a : b, NaN and zeros included). GCC 12 compiles the generic
// vector comparisons and ?: of 512-bit vectors lane by lane. Not always_inline, as
// any_lane above: inlined into the AVX-512 loops that reach them.
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl")
inline int less_lanes8(Double8 a, Double8 b) { return __builtin_ia32_cmppd512_mask(a, b, 0x11, 0xff, 4); }
inline int at_most_lanes8(Double8 a, Double8 b) { return __builtin_ia32_cmppd512_mask(a, b, 0x12, 0xff, 4); }
inline Double8 larger_lanes8(Double8 a, Double8 b) { return __builtin_ia32_maxpd512_mask(a, b, a, 0xff, 4); }
// v in every lane, -0.0 included (Double8{} + v would make it +0.0), by one vbroadcastsd:
// GCC 12 builds Double8{v, v, ...} in the pair loop by eight masked broadcasts.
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

// The style's settings: fluid viscosity, gap regularisation and cutoff (surface gaps in
// distance units), and which terms are on.
struct Settings {
  double viscosity = 0;
  double h_min = 0;
  double h_cut = 0;
  bool log_terms = true;
};

// Dimensional resistance coefficients of one pair (i, j) at one gap.
// Force units per velocity for x_a, y_a; force per angular velocity for y_b_*; torque per
// angular velocity for y_c_*.
template <class R> struct PairResistanceT {
  R x_a{};     // squeeze: 6 pi eta a_i X^A_11
  R y_a{};     // shear: 6 pi eta a_i Y^A_11
  R y_b_i{};   // shear-rotation seen from i: 4 pi eta a_i^2 Y^B_11(beta)
  R y_b_j{};   // shear-rotation seen from j: 4 pi eta a_j^2 Y^B_11(1/beta)
  R y_c_11{};  // rotation of i: 8 pi eta a_i^3 Y^C_11(beta)
  R y_c_12{};  // rotation coupling: pi eta (a_i + a_j)^3 Y^C_12(beta)
  R y_c_22{};  // rotation of j: 8 pi eta a_j^3 Y^C_11(1/beta)
};
using PairResistance = PairResistanceT<double>;

// Leading coefficients of the resistance functions for beta = a_j / a_i (Jeffrey & Onishi
// 1984; Jeffrey 1992). Each multiplies 1/xi or ln(1/xi) with xi = 2h / (a_i + a_j).
// (Products, not std::pow: these run for every close pair at every step.)
struct ResistanceFunctionCoefficients {
  static double cube(double x) { return x * x * x; }
  static double xa_inverse_gap(double b) { return 2 * b * b / cube(1 + b); }
  static double xa_log(double b) { return b * (1 + 7 * b + b * b) / (5 * cube(1 + b)); }
  static double ya_log(double b) { return 4 * b * (2 + b + 2 * b * b) / (15 * cube(1 + b)); }
  static double yb_log(double b) { return -b * (4 + b) / (5 * (1 + b) * (1 + b)); }
  static double yc11_log(double b) { return 2 * b / (5 * (1 + b)); }
  static double yc12_log(double b) { return 4 * b * b / (5 * cube(1 + b) * (1 + b)); }
};

// Gap-independent part of a pair's resistance: depends on the radii and the viscosity
// only, so the pair style can tabulate it per type pair when every atom of a type has
// the same radius. With 1/xi = (a_i + a_j) / (2h), each coefficient of PairResistance is
// (prefactor / h) or (prefactor * ln(1/xi)).
template <class R> struct PairPrefactorsT {
  R half_radius_sum{};  // (a_i + a_j) / 2
  R xa_inverse_gap{};   // 6 pi eta a_i X^A_11[1/xi] (a_i + a_j) / 2, times 1/h
  R xa_log{};           // 6 pi eta a_i X^A_11[log]
  R ya_log{};           // 6 pi eta a_i Y^A_11[log]
  R yb_i_log{};         // 4 pi eta a_i^2 Y^B_11[log](beta)
  R yb_j_log{};         // 4 pi eta a_j^2 Y^B_11[log](1/beta)
  R yc11_log{};         // 8 pi eta a_i^3 Y^C_11[log](beta)
  R yc12_log{};         // pi eta (a_i + a_j)^3 Y^C_12[log](beta)
  R yc22_log{};         // 8 pi eta a_j^3 Y^C_11[log](1/beta)
  R log_half_radius_sum{};  // ln((a_i + a_j) / 2): ln(1/xi) = log_half_radius_sum - ln h
};
using PairPrefactors = PairPrefactorsT<double>;

inline PairPrefactors pair_prefactors(double a_i, double a_j, const Settings& s) {
  using F = ResistanceFunctionCoefficients;
  constexpr double pi = 3.14159265358979323846;
  const double beta = a_j / a_i;
  const double inverse_beta = a_i / a_j;
  const double eta = s.viscosity;
  PairPrefactors p;
  p.half_radius_sum = 0.5 * (a_i + a_j);
  p.xa_inverse_gap = 6 * pi * eta * a_i * F::xa_inverse_gap(beta) * p.half_radius_sum;
  p.xa_log = 6 * pi * eta * a_i * F::xa_log(beta);
  p.ya_log = 6 * pi * eta * a_i * F::ya_log(beta);
  p.yb_i_log = 4 * pi * eta * a_i * a_i * F::yb_log(beta);
  p.yb_j_log = 4 * pi * eta * a_j * a_j * F::yb_log(inverse_beta);
  p.yc11_log = 8 * pi * eta * a_i * a_i * a_i * F::yc11_log(beta);
  p.yc12_log = pi * eta * F::cube(a_i + a_j) * F::yc12_log(beta);
  p.yc22_log = 8 * pi * eta * a_j * a_j * a_j * F::yc11_log(inverse_beta);
  p.log_half_radius_sum = std::log(p.half_radius_sum);
  return p;
}

// Resistance of a pair with prefactors p at surface gap h. Zero for h >= h_cut; for
// h < h_min (overlapping pairs included) the value at h_min. One division and one log.
// ln(1/xi) is ln((a_i + a_j) / 2) - ln h, not ln((a_i + a_j) / (2h)): the log then waits
// for h only, not for 1/h and a product (the pair loop's longest dependency chain).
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

// Resistance of a pair closer than h_cut (not checked: see resistance_at_gap). keep(v)
// gives v, or for vector lanes v with some lanes set to zero (pairs out of reach): it is
// applied to 1/h and ln(1/xi), so every resistance of such a lane is zero.
template <class R, class Keep>
RHEO_LUBRICATION_INLINE PairResistanceT<R> close_pair_resistance(const PairPrefactorsT<R>& p, R gap,
                                                                 const Settings& s, Keep keep) {
  PairResistanceT<R> r;
  const R h = larger(gap, s.h_min);
  const R inverse_h = keep(1.0 / h);
  r.x_a = p.xa_inverse_gap * inverse_h;
  if (!s.log_terms) return r;
  const R log_xi = keep(p.log_half_radius_sum - log_positive(h));  // ln(1/xi)
  r.x_a = mul_add(p.xa_log, log_xi, r.x_a);
  r.y_a = p.ya_log * log_xi;
  r.y_b_i = p.yb_i_log * log_xi;
  r.y_b_j = p.yb_j_log * log_xi;
  r.y_c_11 = p.yc11_log * log_xi;
  r.y_c_12 = p.yc12_log * log_xi;
  r.y_c_22 = p.yc22_log * log_xi;
  return r;
}
template <class R>
RHEO_LUBRICATION_INLINE PairResistanceT<R> close_pair_resistance(const PairPrefactorsT<R>& p, R gap,
                                                                 const Settings& s) {
  return close_pair_resistance(p, gap, s, [](R v) { return v; });
}

RHEO_LUBRICATION_INLINE PairResistance resistance_at_gap(const PairPrefactors& p, double gap,
                                                         const Settings& s) {
  if (!(gap < s.h_cut)) return {};
  return close_pair_resistance(p, gap, s);
}

// Resistance of a pair with radii a_i, a_j and surface gap h (the same numbers as
// resistance_at_gap(pair_prefactors(a_i, a_j, s), h, s), which is what it does).
inline PairResistance pair_resistance(double a_i, double a_j, double gap, const Settings& s) {
  return resistance_at_gap(pair_prefactors(a_i, a_j, s), gap, s);
}

// Motion of the pair: velocity of j relative to i, and the two angular velocities.
template <class R> struct PairMotionT {
  Vec3T<R> relative_velocity;  // u_j - u_i
  Vec3T<R> omega_i;
  Vec3T<R> omega_j;
};
using PairMotion = PairMotionT<double>;

// Force on i (the force on j is its negative) and the torques on i and j.
template <class R> struct PairLoadsT {
  Vec3T<R> force_i;
  Vec3T<R> torque_i;
  Vec3T<R> torque_j;
};
using PairLoads = PairLoadsT<double>;

// a.b and a x b with each product fused into the sum that follows it (one rounding).
template <class R> RHEO_LUBRICATION_INLINE R dot_fused(Vec3T<R> a, Vec3T<R> b) {
  return mul_add(a.z, b.z, mul_add(a.y, b.y, a.x * b.x));
}
template <class R> RHEO_LUBRICATION_INLINE Vec3T<R> cross_fused(Vec3T<R> a, Vec3T<R> b) {
  return {mul_sub(a.y, b.z, a.z * b.y), mul_sub(a.z, b.x, a.x * b.z), mul_sub(a.x, b.y, a.y * b.x)};
}
// One torque of pair_loads: Y_B (du x n) - (c_i w_i + c_j w_j) + t_n n, t_n = c_i w_i.n + c_j w_j.n.
template <class R>
RHEO_LUBRICATION_INLINE Vec3T<R> pair_torque(R y_b, Vec3T<R> du_x_n, R c_i, R c_j, R t_n, Vec3T<R> wi,
                                             Vec3T<R> wj, Vec3T<R> n) {
  return {mul_add(t_n, n.x, mul_sub(y_b, du_x_n.x, mul_add(c_j, wj.x, c_i * wi.x))),
          mul_add(t_n, n.y, mul_sub(y_b, du_x_n.y, mul_add(c_j, wj.y, c_i * wi.y))),
          mul_add(t_n, n.z, mul_sub(y_b, du_x_n.z, mul_add(c_j, wj.z, c_i * wi.z)))};
}

// Loads of a pair with unit vector n from i to j. Exactly antisymmetric in force, and
// unchanged when i and j are swapped (with n -> -n), by construction of the coefficients:
//   F_i = X_A (du.n) n + Y_A (du - (du.n) n) + Y_B,i (w_i x n) + Y_B,j (w_j x n)
//   T_i = Y_B,i (du x n) - Y_C,11 w_i_perp - Y_C,12 w_j_perp
//   T_j = Y_B,j (du x n) - Y_C,12 w_i_perp - Y_C,22 w_j_perp,   w_perp = w - (w.n) n,
// evaluated in the equivalent form F_i = Y_A du + (X_A - Y_A)(du.n) n + (Y_B,i w_i +
// Y_B,j w_j) x n, T = Y_B (du x n) - (c_i w_i + c_j w_j) + (c_i w_i.n + c_j w_j.n) n
// (fewer operations in the pair style's inner loop; equal up to round-off), products fused
// into the sums that follow them.
template <class R>
RHEO_LUBRICATION_INLINE PairLoadsT<R> pair_loads(const PairResistanceT<R>& r, Vec3T<R> n,
                                                 const PairMotionT<R>& m) {
  const Vec3T<R> du = m.relative_velocity;
  const Vec3T<R> wi = m.omega_i;
  const Vec3T<R> wj = m.omega_j;
  const R du_n = dot_fused(du, n);
  const R wi_n = dot_fused(wi, n);
  const R wj_n = dot_fused(wj, n);
  const R normal = (r.x_a - r.y_a) * du_n;
  const Vec3T<R> w{mul_add(r.y_b_j, wj.x, r.y_b_i * wi.x), mul_add(r.y_b_j, wj.y, r.y_b_i * wi.y),
                   mul_add(r.y_b_j, wj.z, r.y_b_i * wi.z)};
  const Vec3T<R> w_n = cross_fused(w, n);
  PairLoadsT<R> loads;
  loads.force_i = {mul_add(r.y_a, du.x, mul_add(normal, n.x, w_n.x)),
                   mul_add(r.y_a, du.y, mul_add(normal, n.y, w_n.y)),
                   mul_add(r.y_a, du.z, mul_add(normal, n.z, w_n.z))};
  const Vec3T<R> c = cross_fused(du, n);
  const R ti_n = mul_add(r.y_c_12, wj_n, r.y_c_11 * wi_n);
  const R tj_n = mul_add(r.y_c_22, wj_n, r.y_c_12 * wi_n);
  loads.torque_i = pair_torque(r.y_b_i, c, r.y_c_11, r.y_c_12, ti_n, wi, wj, n);
  loads.torque_j = pair_torque(r.y_b_j, c, r.y_c_12, r.y_c_22, tj_n, wi, wj, n);
  return loads;
}

// One-body Stokes drag against the imposed flow: F = -6 pi eta a (u - u_inf),
// T = -8 pi eta a^3 (omega - omega_inf).
template <class R> struct DragLoadsT {
  Vec3T<R> force;
  Vec3T<R> torque;
};
using DragLoads = DragLoadsT<double>;

// The two coefficients, -6 pi eta a and -8 pi eta a^3 (the pair style's AVX2 drag loop
// applies them to whole rows of four atoms).
template <class R> struct DragCoefficientsT {
  R translation;
  R rotation;
};
template <class R>
RHEO_LUBRICATION_INLINE DragCoefficientsT<R> stokes_drag_coefficients(R a, double viscosity) {
  constexpr double pi = 3.14159265358979323846;
  return {-(6 * pi * viscosity * a), -(8 * pi * viscosity * a * a * a)};
}

template <class R>
RHEO_LUBRICATION_INLINE DragLoadsT<R> stokes_drag(R a, double viscosity, Vec3T<R> velocity_minus_flow,
                                                  Vec3T<R> omega_minus_flow) {
  const DragCoefficientsT<R> c = stokes_drag_coefficients(a, viscosity);
  return {c.translation * velocity_minus_flow, c.rotation * omega_minus_flow};
}

// Magnitude of the single-sphere stresslet S = (20/3) pi eta a^3 E_inf; summed over the
// particles it is the Einstein viscosity 2.5 phi eta.
inline double stresslet_coefficient(double a, double viscosity) {
  constexpr double pi = 3.14159265358979323846;
  return 20.0 / 3.0 * pi * viscosity * a * a * a;
}

}  // namespace rheo::lubrication
