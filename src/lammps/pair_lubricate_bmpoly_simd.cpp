// The vector versions of pair_style lubricate/bmpoly's loops (see
// pair_lubricate_bmpoly_simd.h): the close pairs, the close list's filter and the drag,
// four or eight pairs or atoms per register. Same operations in the same order as the
// reference loops of pair_lubricate_bmpoly.cpp, so the same numbers bit for bit
// (tests/lammps/test_pair_lubricate_bmpoly.cpp, tests/test_lubrication_resistance.cpp).
// Compiled with -ffp-contract=off (CMakeLists.txt): the only fused multiply-adds are
// those written in simd_lanes.h.
#include "lammps/pair_lubricate_bmpoly_simd.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "atom.h"
#include "force.h"

using namespace LAMMPS_NS;
using rheo::lubrication::larger;
using rheo::lubrication::Vec3;

/* ----------------------------------------------------------------------
   the variant for this CPU: the one dispatch between the reference and the vector loops
------------------------------------------------------------------------- */

Pair *LAMMPS_NS::create_pair_lubricate_bmpoly(LAMMPS *lmp)
{
  enum class Kernels { reference, avx2, avx512 };
  Kernels kernels = Kernels::reference;
#if defined(RHEO_LUBRICATION_LANES)
  // Four close pairs at a time where the CPU has AVX2 and FMA, eight where it also has
  // AVX-512 F, DQ and VL. RHEO_BMPOLY_NO_AVX512 (four) and RHEO_BMPOLY_NO_AVX2 (the
  // reference loops) in the environment choose narrower ones, for tests.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
      !std::getenv("RHEO_BMPOLY_NO_AVX2")) {
    kernels = Kernels::avx2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && !std::getenv("RHEO_BMPOLY_NO_AVX512"))
      kernels = Kernels::avx512;
  }
#endif
  switch (kernels) {
#if defined(RHEO_LUBRICATION_LANES8)
    case Kernels::avx512:
      return new PairLubricateBmpolyAvx512(lmp);
#endif
#if defined(RHEO_LUBRICATION_LANES)
    case Kernels::avx2:
      return new PairLubricateBmpolyAvx2(lmp);
#endif
    default:
      return new PairLubricateBmpoly(lmp);
  }
}

#if defined(RHEO_LUBRICATION_LANES)

namespace {
// (x, y) of a row as one 128-bit operation: the same numbers as two scalar ones.
typedef double Double2 __attribute__((vector_size(16)));
RHEO_LUBRICATION_INLINE Double2 load2(const double *p) {
  Double2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RHEO_LUBRICATION_INLINE void store2(double *p, Double2 v) { std::memcpy(p, &v, sizeof v); }

// Four or eight pairs' numbers in one register (Double4, Double8), and the loads,
// stores and tests of the loops below on them.
template <class R> struct Lanes;
using rheo::lubrication::Double4;
#if !defined(__clang__)
// vsqrtpd (correctly rounded, as sqrtsd: the same numbers), vmovmskpd and vinsertf128
// from memory, which generic vectors do not reach (std::sqrt lane by lane also tests for errno). The builtins exist
// only for AVX targets: declared so here, not always_inline (GCC refuses that into the
// templates), and inlined into the AVX2 loops that call them.
#pragma GCC push_options
#pragma GCC target("avx2")
inline Double4 sqrt_lanes(Double4 v) { return __builtin_ia32_sqrtpd256(v); }
// (x, y) of two rows as one register: vmovupd and vinsertf128 from memory.
inline Double4 two_rows(const double *lo, const double *hi) {
  return __builtin_ia32_vinsertf128_pd256(__builtin_ia32_pd256_pd(load2(lo)), load2(hi), 1);
}
template <class M> inline int lane_bits(M mask) {
  return __builtin_ia32_movmskpd256(reinterpret_cast<Double4>(mask));
}
// The low and high 128-bit halves (no instruction, vextractf128).
inline Double2 low_half(Double4 v) { return __builtin_ia32_pd_pd256(v); }
inline Double2 high_half(Double4 v) { return __builtin_ia32_vextractf128_pd256(v, 1); }
#pragma GCC pop_options
#else
template <class M> RHEO_LUBRICATION_INLINE int lane_bits(M m) {
  return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8);
}
RHEO_LUBRICATION_INLINE Double4 two_rows(const double *lo, const double *hi) {
  return Double4{lo[0], lo[1], hi[0], hi[1]};
}
RHEO_LUBRICATION_INLINE Double2 low_half(Double4 v) { return Double2{v[0], v[1]}; }
RHEO_LUBRICATION_INLINE Double2 high_half(Double4 v) { return Double2{v[2], v[3]}; }
#endif
template <> struct Lanes<Double4> {
  static constexpr int count = 4;
  template <class G> RHEO_LUBRICATION_INLINE static Double4 gather(G g) {
    return Double4{g(0), g(1), g(2), g(3)};
  }
  RHEO_LUBRICATION_INLINE static Double4 load(const double *p) {
    Double4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  RHEO_LUBRICATION_INLINE static Double4 broadcast(double v) { return Double4{v, v, v, v}; }
  RHEO_LUBRICATION_INLINE static void store(double *p, Double4 v) { std::memcpy(p, &v, sizeof v); }
  // The rows (x, y, z) at offsets index(0..3) of base as x, y and z lanes: (x, y) and
  // (y, z) of two atoms are one 256-bit register each (two 128-bit loads), unpacked into
  // x, y and z (z so: two loads and a shuffle fewer than four scalar loads).
  template <class I>
  RHEO_LUBRICATION_INLINE static rheo::lubrication::Vec3T<Double4> rows(const double *base, I index);
  // Four vectors transposed, row[lane][k, k + 4) = (a, b, c, d)[lane].
  RHEO_LUBRICATION_INLINE static void store_rows(double (*row)[8], int k, Double4 a, Double4 b,
                                                 Double4 c, Double4 d);
  RHEO_LUBRICATION_INLINE static double get(Double4 v, int lane) { return v[lane]; }
  typedef long long Mask4 __attribute__((vector_size(32)));
  RHEO_LUBRICATION_INLINE static Mask4 within(Double4 rsq, Double4 reach_sq, Double4 gap,
                                              double h_cut) {
    return (rsq < reach_sq) & (gap < Double4{h_cut, h_cut, h_cut, h_cut});
  }
  // The mask kept as a Double4 (CloseStage::within), and v where it is set, else +0.
  RHEO_LUBRICATION_INLINE static Double4 as_bits(Mask4 m) { return reinterpret_cast<Double4>(m); }
  RHEO_LUBRICATION_INLINE static Double4 zero_unless(Double4 bits, Double4 v) {
    return reinterpret_cast<Double4>(reinterpret_cast<Mask4>(bits) & reinterpret_cast<Mask4>(v));
  }
#if !defined(__clang__)
  RHEO_LUBRICATION_INLINE static Double4 sqrt(Double4 v) { return sqrt_lanes(v); }
  RHEO_LUBRICATION_INLINE static bool any(Mask4 m) { return lane_bits(m) != 0; }
#else
  RHEO_LUBRICATION_INLINE static Double4 sqrt(Double4 v) {
    return Double4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
  }
  RHEO_LUBRICATION_INLINE static bool any(Mask4 m) { return m[0] | m[1] | m[2] | m[3]; }
#endif
};

// Four consecutive atoms' triples (12 doubles) as x, y and z lanes, and back: the drag
// loop reads and writes whole rows instead of gathering lane by lane.
#if defined(__clang__)
#define RHEO_SHUFFLE(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)
#else
typedef long long Index4 __attribute__((vector_size(32)));
#define RHEO_SHUFFLE(a, b, i, j, k, l) __builtin_shuffle(a, b, Index4{i, j, k, l})
#endif
RHEO_LUBRICATION_INLINE void lanes_of_rows(Double4 a, Double4 b, Double4 c, Double4 &x, Double4 &y,
                                           Double4 &z) {
  // a, b, c: x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
  x = RHEO_SHUFFLE(RHEO_SHUFFLE(a, b, 0, 3, 6, 0), c, 0, 1, 2, 5);
  y = RHEO_SHUFFLE(RHEO_SHUFFLE(a, b, 1, 4, 7, 0), c, 0, 1, 2, 6);
  z = RHEO_SHUFFLE(RHEO_SHUFFLE(a, b, 2, 5, 0, 0), c, 0, 1, 4, 7);
}
RHEO_LUBRICATION_INLINE void rows_of(Double4 x, Double4 y, Double4 z, Double4 &a, Double4 &b,
                                     Double4 &c) {
  a = RHEO_SHUFFLE(RHEO_SHUFFLE(x, y, 0, 4, 1, 1), z, 0, 1, 4, 2);
  b = RHEO_SHUFFLE(RHEO_SHUFFLE(y, z, 1, 5, 1, 2), x, 0, 1, 6, 3);
  c = RHEO_SHUFFLE(RHEO_SHUFFLE(z, x, 2, 7, 2, 3), y, 0, 1, 7, 3);
}
// One number per atom spread over the four atoms' rows: c0 c0 c0 c1 | c1 c1 c2 c2 | c2 c3 c3 c3.
RHEO_LUBRICATION_INLINE void spread_over_rows(Double4 v, Double4 &a, Double4 &b, Double4 &c) {
  a = RHEO_SHUFFLE(v, v, 0, 0, 0, 1);
  b = RHEO_SHUFFLE(v, v, 1, 1, 2, 2);
  c = RHEO_SHUFFLE(v, v, 2, 3, 3, 3);
}
// The y of each x slot's atom, in that slot, for the rows at p (c: the third, loaded):
// the rows one double on (y0 z0 x1 y1 | z1 x2 y2 z2), and c one lane on (no load reaches
// past the four atoms' rows).
RHEO_LUBRICATION_INLINE void y_at_x_slots(const double *p, Double4 c, Double4 &ya, Double4 &yb,
                                          Double4 &yc) {
  std::memcpy(&ya, p + 1, sizeof ya);
  std::memcpy(&yb, p + 5, sizeof yb);
  yc = RHEO_SHUFFLE(c, c, 1, 2, 3, 3);
}
RHEO_LUBRICATION_INLINE Double4 load4(const double *p) {
  Double4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RHEO_LUBRICATION_INLINE void store4(double *p, Double4 v) { std::memcpy(p, &v, sizeof v); }
RHEO_LUBRICATION_INLINE void Lanes<Double4>::store_rows(double (*row)[8], int k, Double4 a,
                                                        Double4 b, Double4 c, Double4 d) {
  const Double4 ab_lo = RHEO_SHUFFLE(a, b, 0, 4, 2, 6), ab_hi = RHEO_SHUFFLE(a, b, 1, 5, 3, 7);
  const Double4 cd_lo = RHEO_SHUFFLE(c, d, 0, 4, 2, 6), cd_hi = RHEO_SHUFFLE(c, d, 1, 5, 3, 7);
  store4(row[0] + k, RHEO_SHUFFLE(ab_lo, cd_lo, 0, 1, 4, 5));
  store4(row[1] + k, RHEO_SHUFFLE(ab_hi, cd_hi, 0, 1, 4, 5));
  store4(row[2] + k, RHEO_SHUFFLE(ab_lo, cd_lo, 2, 3, 6, 7));
  store4(row[3] + k, RHEO_SHUFFLE(ab_hi, cd_hi, 2, 3, 6, 7));
}
template <class I>
RHEO_LUBRICATION_INLINE rheo::lubrication::Vec3T<Double4> Lanes<Double4>::rows(const double *base,
                                                                               I index) {
  const double *p0 = base + index(0), *p1 = base + index(1);
  const double *p2 = base + index(2), *p3 = base + index(3);
  const Double4 a = two_rows(p0, p2), b = two_rows(p1, p3);
  const Double4 a_yz = two_rows(p0 + 1, p2 + 1), b_yz = two_rows(p1 + 1, p3 + 1);
  return {RHEO_SHUFFLE(a, b, 0, 4, 2, 6), RHEO_SHUFFLE(a, b, 1, 5, 3, 7),
          RHEO_SHUFFLE(a_yz, b_yz, 1, 5, 3, 7)};
}
#undef RHEO_SHUFFLE

#if defined(RHEO_LUBRICATION_LANES8)
using rheo::lubrication::Double8;
using rheo::lubrication::Mask8;
using rheo::lubrication::broadcast8;
typedef long long Index8 __attribute__((vector_size(64)));
#define RHEO_SHUFFLE8(a, b, ...) __builtin_shuffle(a, b, Index8{__VA_ARGS__})
// vsqrtpd, vpmovm2q and the 128-bit inserts from memory, for the AVX-512 loop (declared
// as sqrt_lanes above).
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl")
inline Double8 sqrt_lanes8(Double8 v) { return __builtin_ia32_sqrtpd512_mask(v, v, 0xff, 4); }
// A lane mask (bits of an int) as all bits set or clear per lane (vpmovm2q).
inline Double8 bits_of_mask8(int m) {
  return reinterpret_cast<Double8>(__builtin_ia32_cvtmask2q512(static_cast<unsigned char>(m)));
}
// (x, y) of four rows as one register, lanes a a b b c c d d.
inline Double8 four_rows(const double *a, const double *b, const double *c, const double *d) {
  const Double4 ab = __builtin_ia32_vinsertf128_pd256(__builtin_ia32_pd256_pd(load2(a)), load2(b), 1);
  const Double4 cd = __builtin_ia32_vinsertf128_pd256(__builtin_ia32_pd256_pd(load2(c)), load2(d), 1);
  const Double8 ab8 = __builtin_ia32_pd512_256pd(ab);
  return __builtin_ia32_insertf64x4_mask(ab8, cd, 1, ab8, 0xff);
}
#pragma GCC pop_options
template <> struct Lanes<Double8> {
  static constexpr int count = 8;
  template <class G> RHEO_LUBRICATION_INLINE static Double8 gather(G g) {
    return Double8{g(0), g(1), g(2), g(3), g(4), g(5), g(6), g(7)};
  }
  RHEO_LUBRICATION_INLINE static Double8 broadcast(double v) { return rheo::lubrication::broadcast8(v); }
  RHEO_LUBRICATION_INLINE static Double8 load(const double *p) {
    Double8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  RHEO_LUBRICATION_INLINE static void store(double *p, Double8 v) { std::memcpy(p, &v, sizeof v); }
  // The rows (x, y, z) at offsets index(0..7) of base as x, y and z lanes: (x, y) and
  // (y, z) of four atoms per register, unpacked into x, y and z.
  template <class I>
  RHEO_LUBRICATION_INLINE static rheo::lubrication::Vec3T<Double8> rows(const double *base, I index) {
    const double *p[8];
    for (int lane = 0; lane < 8; lane++) p[lane] = base + index(lane);
    const Double8 xy_even = four_rows(p[0], p[2], p[4], p[6]), xy_odd = four_rows(p[1], p[3], p[5], p[7]);
    const Double8 yz_even = four_rows(p[0] + 1, p[2] + 1, p[4] + 1, p[6] + 1);
    const Double8 yz_odd = four_rows(p[1] + 1, p[3] + 1, p[5] + 1, p[7] + 1);
    return {RHEO_SHUFFLE8(xy_even, xy_odd, 0, 8, 2, 10, 4, 12, 6, 14),
            RHEO_SHUFFLE8(xy_even, xy_odd, 1, 9, 3, 11, 5, 13, 7, 15),
            RHEO_SHUFFLE8(yz_even, yz_odd, 1, 9, 3, 11, 5, 13, 7, 15)};
  }
  // Four vectors transposed, row[lane][k, k + 4) = (a, b, c, d)[lane]: pairs of rows as
  // one register, written as two 256-bit halves (the apply loop's 128-bit reads never
  // span two stores).
  RHEO_LUBRICATION_INLINE static void store_rows(double (*row)[8], int k, Double8 a, Double8 b,
                                                 Double8 c, Double8 d) {
    const Double8 ab_lo = RHEO_SHUFFLE8(a, b, 0, 8, 2, 10, 4, 12, 6, 14);
    const Double8 ab_hi = RHEO_SHUFFLE8(a, b, 1, 9, 3, 11, 5, 13, 7, 15);
    const Double8 cd_lo = RHEO_SHUFFLE8(c, d, 0, 8, 2, 10, 4, 12, 6, 14);
    const Double8 cd_hi = RHEO_SHUFFLE8(c, d, 1, 9, 3, 11, 5, 13, 7, 15);
    const Double8 rows_of[4] = {RHEO_SHUFFLE8(ab_lo, cd_lo, 0, 1, 8, 9, 2, 3, 10, 11),     // 0, 2
                                RHEO_SHUFFLE8(ab_hi, cd_hi, 0, 1, 8, 9, 2, 3, 10, 11),     // 1, 3
                                RHEO_SHUFFLE8(ab_lo, cd_lo, 4, 5, 12, 13, 6, 7, 14, 15),   // 4, 6
                                RHEO_SHUFFLE8(ab_hi, cd_hi, 4, 5, 12, 13, 6, 7, 14, 15)};  // 5, 7
    for (int q = 0; q < 4; q++) {
      const int lane = 4 * (q / 2) + q % 2;
      std::memcpy(row[lane] + k, &rows_of[q], 4 * sizeof(double));
      std::memcpy(row[lane + 2] + k, reinterpret_cast<const double *>(&rows_of[q]) + 4,
                  4 * sizeof(double));
    }
  }
  RHEO_LUBRICATION_INLINE static double get(Double8 v, int lane) { return v[lane]; }
  // Lane masks as bits of an int (see less_lanes8).
  RHEO_LUBRICATION_INLINE static int within(Double8 rsq, Double8 reach_sq, Double8 gap,
                                            double h_cut) {
    using rheo::lubrication::less_lanes8;
    return less_lanes8(rsq, reach_sq) & less_lanes8(gap, broadcast8(h_cut));
  }
  RHEO_LUBRICATION_INLINE static Double8 as_bits(int m) { return bits_of_mask8(m); }
  RHEO_LUBRICATION_INLINE static Double8 zero_unless(Double8 bits, Double8 v) {
    return reinterpret_cast<Double8>(reinterpret_cast<Mask8>(bits) & reinterpret_cast<Mask8>(v));
  }
  RHEO_LUBRICATION_INLINE static Double8 sqrt(Double8 v) { return sqrt_lanes8(v); }
  RHEO_LUBRICATION_INLINE static bool any(int m) { return m != 0; }
};

// Eight consecutive atoms' triples (24 doubles, three registers) as x, y and z lanes, and
// back: two two-register permutations (vpermt2pd) per vector.
RHEO_LUBRICATION_INLINE void lanes_of_rows(Double8 a, Double8 b, Double8 c, Double8 &x, Double8 &y,
                                           Double8 &z) {
  // a, b, c: x0 y0 z0 x1 y1 z1 x2 y2 | z2 x3 y3 z3 x4 y4 z4 x5 | y5 z5 x6 y6 z6 x7 y7 z7
  x = RHEO_SHUFFLE8(RHEO_SHUFFLE8(a, b, 0, 3, 6, 9, 12, 15, 0, 0), c, 0, 1, 2, 3, 4, 5, 10, 13);
  y = RHEO_SHUFFLE8(RHEO_SHUFFLE8(a, b, 1, 4, 7, 10, 13, 0, 0, 0), c, 0, 1, 2, 3, 4, 8, 11, 14);
  z = RHEO_SHUFFLE8(RHEO_SHUFFLE8(a, b, 2, 5, 8, 11, 14, 0, 0, 0), c, 0, 1, 2, 3, 4, 9, 12, 15);
}
RHEO_LUBRICATION_INLINE void rows_of(Double8 x, Double8 y, Double8 z, Double8 &a, Double8 &b,
                                     Double8 &c) {
  a = RHEO_SHUFFLE8(RHEO_SHUFFLE8(x, y, 0, 8, 0, 1, 9, 0, 2, 10), z, 0, 1, 8, 3, 4, 9, 6, 7);
  b = RHEO_SHUFFLE8(RHEO_SHUFFLE8(x, y, 0, 3, 11, 0, 4, 12, 0, 5), z, 10, 1, 2, 11, 4, 5, 12, 7);
  c = RHEO_SHUFFLE8(RHEO_SHUFFLE8(x, y, 13, 0, 6, 14, 0, 7, 15, 0), z, 0, 13, 2, 3, 14, 5, 6, 15);
}
// One number per atom spread over the eight atoms' rows (vpermpd).
RHEO_LUBRICATION_INLINE void spread_over_rows(Double8 v, Double8 &a, Double8 &b, Double8 &c) {
  a = __builtin_shuffle(v, Index8{0, 0, 0, 1, 1, 1, 2, 2});
  b = __builtin_shuffle(v, Index8{2, 3, 3, 3, 4, 4, 4, 5});
  c = __builtin_shuffle(v, Index8{5, 5, 6, 6, 6, 7, 7, 7});
}
// As for four atoms: the rows one double on, and c one lane on.
RHEO_LUBRICATION_INLINE void y_at_x_slots(const double *p, Double8 c, Double8 &ya, Double8 &yb,
                                          Double8 &yc) {
  std::memcpy(&ya, p + 1, sizeof ya);
  std::memcpy(&yb, p + 9, sizeof yb);
  yc = __builtin_shuffle(c, Index8{1, 2, 3, 4, 5, 6, 7, 7});
}
#undef RHEO_SHUFFLE8
#endif
}  // namespace

// One pair's loads added pair after pair, as a loop over the pairs would: force (fxy, fz)
// and torque (tixy, tiz) on atom i3, and when jw3 >= 0 minus that force and the torque
// (tjxy, tjz) on jw3 (x and y of each update one 128-bit operation).
RHEO_LUBRICATION_INLINE void add_pair_loads(double *f, double *torque, int i3, int jw3, Double2 fxy,
                                            double fz, Double2 tixy, double tiz, Double2 tjxy,
                                            double tjz)
{
  double *fi = f + i3, *ti = torque + i3;
  store2(fi, load2(fi) + fxy);
  fi[2] += fz;
  store2(ti, load2(ti) + tixy);
  ti[2] += tiz;
  if (jw3 >= 0) {
    double *fj = f + jw3, *tj = torque + jw3;
    store2(fj, load2(fj) - fxy);
    fj[2] -= fz;
    store2(tj, load2(tj) + tjxy);
    tj[2] += tjz;
  }
}

// The loads of Lanes<R>::count pairs applied pair after pair, from the loads transposed
// into one row per pair (fx fy tix tiy | tjx tjy fz tiz, and tjz), so that x and y of each
// update are one 128-bit operation. No 128-bit read spans the two 256-bit halves written
// by store_rows: such a read cannot be forwarded from the stores and waits for them to
// reach the cache.
template <class R, class C>
RHEO_LUBRICATION_INLINE void apply_loads_from_rows(const C *c, double *f, double *torque,
                                                   const rheo::lubrication::PairLoadsT<R> &loads)
{
  using L = Lanes<R>;
  alignas(64) double out[L::count][8];
  alignas(64) double out_tjz[L::count];
  L::store_rows(out, 0, loads.force_i.x, loads.force_i.y, loads.torque_i.x, loads.torque_i.y);
  L::store_rows(out, 4, loads.torque_j.x, loads.torque_j.y, loads.force_i.z, loads.torque_i.z);
  L::store(out_tjz, loads.torque_j.z);
#pragma GCC unroll 8
  for (int lane = 0; lane < L::count; lane++) {
    const double *o = out[lane];
    add_pair_loads(f, torque, c[lane].i3, c[lane].jw3, load2(o), o[6], load2(o + 2), o[7],
                   load2(o + 4), out_tjz[lane]);
  }
}

// apply_loads_from_rows for four lanes without the trip through memory: the (x, y)
// pairs of each pair's force and torques are 128-bit halves of interleaved registers,
// the z components lanes of their own. The same additions in the same order.
template <class C>
RHEO_LUBRICATION_INLINE void apply_loads4(const C *c, double *f, double *torque,
                                          const rheo::lubrication::PairLoadsT<Double4> &loads)
{
  // (a0 b0 a2 b2) and (a1 b1 a3 b3)
#if defined(__clang__)
#define RHEO_EVEN(a, b) __builtin_shufflevector(a, b, 0, 4, 2, 6)
#define RHEO_ODD(a, b) __builtin_shufflevector(a, b, 1, 5, 3, 7)
#else
  typedef long long Index4 __attribute__((vector_size(32)));
#define RHEO_EVEN(a, b) __builtin_shuffle(a, b, Index4{0, 4, 2, 6})
#define RHEO_ODD(a, b) __builtin_shuffle(a, b, Index4{1, 5, 3, 7})
#endif
  const Double4 f_even = RHEO_EVEN(loads.force_i.x, loads.force_i.y);
  const Double4 f_odd = RHEO_ODD(loads.force_i.x, loads.force_i.y);
  const Double4 ti_even = RHEO_EVEN(loads.torque_i.x, loads.torque_i.y);
  const Double4 ti_odd = RHEO_ODD(loads.torque_i.x, loads.torque_i.y);
  const Double4 tj_even = RHEO_EVEN(loads.torque_j.x, loads.torque_j.y);
  const Double4 tj_odd = RHEO_ODD(loads.torque_j.x, loads.torque_j.y);
#undef RHEO_EVEN
#undef RHEO_ODD
  const Double2 fxy[4] = {low_half(f_even), low_half(f_odd), high_half(f_even), high_half(f_odd)};
  const Double2 tixy[4] = {low_half(ti_even), low_half(ti_odd), high_half(ti_even), high_half(ti_odd)};
  const Double2 tjxy[4] = {low_half(tj_even), low_half(tj_odd), high_half(tj_even), high_half(tj_odd)};
#pragma GCC unroll 4
  for (int lane = 0; lane < 4; lane++)
    add_pair_loads(f, torque, c[lane].i3, c[lane].jw3, fxy[lane], loads.force_i.z[lane], tixy[lane],
                   loads.torque_i.z[lane], tjxy[lane], loads.torque_j.z[lane]);
}

/* ----------------------------------------------------------------------
   loads of Lanes<R>::count close pairs with tabulated prefactors, close_[c0], ...
   (with one_type_pair, all of the type pair of the first)
------------------------------------------------------------------------- */

PairLubricateBmpolyAvx2::CloseArrays PairLubricateBmpolyAvx2::close_arrays() const
{
  return {close_.data(),
          type_prefactors_.data(),
          type_reach_sq_.data(),
          type_splat_.data(),
          rows<const double>(atom->x),
          rows<const double>(atom->v),
          rows<const double>(atom->omega),
          rows<double>(atom->f),
          rows<double>(atom->torque),
          lub_};
}

#define RHEO_LANES(expr) L::gather([&](int lane) { const Candidate &q = c[lane]; return (expr); })
#define RHEO_SPLAT(field) L::load(a.splat + (c[0].k * splat_fields + (field)) * splat_width)
#define RHEO_PREFACTOR(name)                                                                 \
  (one_type_pair                                                                             \
       ? RHEO_SPLAT(offsetof(rheo::lubrication::PairPrefactors, name) / sizeof(double)) \
       : RHEO_LANES(table[q.k].name))

template <class R, bool one_type_pair>
RHEO_LUBRICATION_INLINE bool PairLubricateBmpolyAvx2::close_pair_geometry(const CloseArrays &a, int c0,
                                                                      CloseStage<R> &s) const
{
  using L = Lanes<R>;
  using rheo::lubrication::Vec3T;
  const Candidate *c = a.close + c0;
  const rheo::lubrication::PairPrefactors *table = a.prefactors;
  const double *reach_sq = a.reach_sq;
  const double *x = a.x;
  const auto at_i = [c](int lane) { return c[lane].i3; };
  const auto at_j = [c](int lane) { return c[lane].j3; };
  const Vec3T<R> d = L::rows(x, at_j) - L::rows(x, at_i);    // i to j
  const R rsq = d.x * d.x + d.y * d.y + d.z * d.z;
  const R r = L::sqrt(rsq);
  const R gap = r - 2.0 * RHEO_PREFACTOR(half_radius_sum);
  // Within reach: by rsq (as the candidates are chosen) and by the gap.
  const R reach = one_type_pair ? RHEO_SPLAT(splat_fields - 1) : RHEO_LANES(reach_sq[q.k]);
  const auto within = L::within(rsq, reach, gap, a.settings.h_cut);
  if (!L::any(within)) return false;
  s.gap = gap;
  s.within = L::as_bits(within);
  const R inverse_r = 1.0 / r;
  s.n = {d.x * inverse_r, d.y * inverse_r, d.z * inverse_r};
  return true;
}

template <class R, bool one_type_pair>
RHEO_LUBRICATION_INLINE void PairLubricateBmpolyAvx2::close_pair_resistances(const CloseArrays &a, int c0,
                                                                         CloseStage<R> &s) const
{
  using L = Lanes<R>;
  const Candidate *c = a.close + c0;
  const rheo::lubrication::PairPrefactors *table = a.prefactors;
  const rheo::lubrication::PairPrefactorsT<R> p{
      RHEO_PREFACTOR(half_radius_sum), RHEO_PREFACTOR(xa_inverse_gap), RHEO_PREFACTOR(xa_log),
      RHEO_PREFACTOR(ya_log),          RHEO_PREFACTOR(yb_i_log),       RHEO_PREFACTOR(yb_j_log),
      RHEO_PREFACTOR(yc11_log),        RHEO_PREFACTOR(yc12_log),       RHEO_PREFACTOR(yc22_log),
      RHEO_PREFACTOR(log_half_radius_sum)};
  // Zero out of reach: the pair then adds zero loads.
  const R within = s.within;
  s.resistance = rheo::lubrication::close_pair_resistance(
      p, s.gap, a.settings, [within](R v) { return L::zero_unless(within, v); });
}
#undef RHEO_PREFACTOR
#undef RHEO_SPLAT
#undef RHEO_LANES

template <class R, bool tally>
RHEO_LUBRICATION_INLINE void PairLubricateBmpolyAvx2::close_pair_apply(const CloseArrays &a, int c0,
                                                                   const CloseStage<R> &s)
{
  using L = Lanes<R>;
  using rheo::lubrication::Vec3T;
  const Candidate *c = a.close + c0;
  const double *v = a.v;
  const double *omega = a.omega;
  double *f = a.f;
  double *torque = a.torque;
  const R gap = s.gap;
  if (tally && eflag_global)
    for (int lane = 0; lane < L::count; lane++) {
      const double g = L::get(gap, lane);
      if (g < 0 && c[lane].k != padding) {
        // A pair split across ranks under newton off is seen by both: half each.
        const double weight = c[lane].jw3 >= 0 ? 1.0 : 0.5;
        pvector[0] -= weight * g;
        pvector[1] += weight;
      }
    }

  const auto &resistance = s.resistance;
  const Vec3T<R> n = s.n;
  const auto at_i = [c](int lane) { return c[lane].i3; };
  const auto at_j = [c](int lane) { return c[lane].j3; };
  const Vec3T<R> du = L::rows(v, at_j) - L::rows(v, at_i);
  const Vec3T<R> omega_i = L::rows(omega, at_i), omega_j = L::rows(omega, at_j);
  const auto loads = rheo::lubrication::pair_loads(resistance, n, {du, omega_i, omega_j});

  if constexpr (std::is_same_v<R, Double4>)
    apply_loads4(c, f, torque, loads);
  else
    apply_loads_from_rows<R>(c, f, torque, loads);
  if (tally && vflag_either)    // (virial steps only: out of the loops that apply the loads)
    for (int lane = 0; lane < L::count; lane++) {
      if (c[lane].k == padding) continue;
      // Symmetric pair virial (x_i - x_j) (x) F_i; LAMMPS reports P = -sigma from it.
      // Tallied on jw when it receives j's loads (whole pair here), else half on i.
      const int i3 = c[lane].i3, jw3 = c[lane].jw3;
      const double *xi = a.x + i3, *xj = a.x + c[lane].j3;
      const double dx = xj[0] - xi[0], dy = xj[1] - xi[1], dz = xj[2] - xi[2];
      const double fx = L::get(loads.force_i.x, lane), fy = L::get(loads.force_i.y, lane),
                   fz = L::get(loads.force_i.z, lane);
      v_tally_tensor(i3 / 3, (jw3 >= 0 ? jw3 : c[lane].j3) / 3, atom->nlocal, force->newton_pair, -dx * fx,
                     -dy * fy, -dz * fz, -0.5 * (dx * fy + dy * fx), -0.5 * (dx * fz + dz * fx),
                     -0.5 * (dy * fz + dz * fy));
    }
}

// The loads of close_[c0, c0 + L::count m), L::count pairs at a time; returns the end.
// Vector lanes without compiler contraction: the same IEEE operations as the reference
// loop, so the same numbers (a lane out of reach adds zero loads where it skips the
// pair). close_ is in runs of one type pair: a group whose first and last pairs share it
// shares the prefactors.
template <class R, bool tally>
RHEO_LUBRICATION_INLINE int PairLubricateBmpolyAvx2::close_pairs_in_blocks(int c0, int nclose)
{
  constexpr int lanes = Lanes<R>::count;
  const CloseArrays a = close_arrays();
  const Candidate *close = a.close;
  // Blocks of 64 pairs: the stages of a block first, in two passes (geometry: square
  // root and 1/r; resistances: 1/h and the log), then their loads in order. Each pass is
  // a short loop of independent chains, so the CPU overlaps several groups' chains (one
  // pass of both was too long for that: the log's wait showed).
  constexpr int block = 64 / lanes;
  // Not value-initialized: each stage is written before it is read, and zeroing them
  // (their resistances default to zero) would be a store per field and group per call.
  union UninitializedStages {
    CloseStage<R> at[block];
    UninitializedStages() {}
  } stages;
  CloseStage<R> *stage = stages.at;
  enum : unsigned char { out_of_reach, one_type_pair, mixed };
  unsigned char staged[block];
  const int ngroups = (nclose - c0) / lanes;
  for (int g0 = 0; g0 < ngroups; g0 += block) {
    const int nb = ngroups - g0 < block ? ngroups - g0 : block;
    for (int b = 0; b < nb; b++) {
      const int c = c0 + lanes * (g0 + b);
      if (close[c].k == close[c + lanes - 1].k)
        staged[b] = close_pair_geometry<R, true>(a, c, stage[b]) ? one_type_pair : out_of_reach;
      else
        staged[b] = close_pair_geometry<R, false>(a, c, stage[b]) ? mixed : out_of_reach;
    }
    for (int b = 0; b < nb; b++) {
      const int c = c0 + lanes * (g0 + b);
      if (staged[b] == one_type_pair)
        close_pair_resistances<R, true>(a, c, stage[b]);
      else if (staged[b] == mixed)
        close_pair_resistances<R, false>(a, c, stage[b]);
    }
    for (int b = 0; b < nb; b++) {
      const int c = c0 + lanes * (g0 + b);
      if (staged[b] != out_of_reach) close_pair_apply<R, tally>(a, c, stage[b]);
    }
  }
  return c0 + lanes * ngroups;
}

// (FMA: the fused multiply-adds of simd_lanes.h are single instructions.)
__attribute__((target("avx2,fma"))) int PairLubricateBmpolyAvx2::close_pairs_avx2(int c0, int nclose)
{
  return eflag_global || vflag_either ? close_pairs_in_blocks<Double4, true>(c0, nclose)
                                      : close_pairs_in_blocks<Double4, false>(c0, nclose);
}
#if defined(RHEO_LUBRICATION_LANES8)
__attribute__((target("avx512f,avx512dq,avx512vl"))) int
PairLubricateBmpolyAvx512::close_pairs_avx512(int c0, int nclose)
{
  return eflag_global || vflag_either ? close_pairs_in_blocks<Double8, true>(c0, nclose)
                                      : close_pairs_in_blocks<Double8, false>(c0, nclose);
}
#endif

// The filter of build_close_list on candidates [0, 4 m), four at a time; returns 4 m.
// Each candidate's rsq by the reference loop's operations (x and y as one 128-bit
// subtraction), one comparison for four, and no branch on its outcome: every candidate
// is stored at nclose, which then moves past the kept ones only.
__attribute__((target("avx2"))) int PairLubricateBmpolyAvx2::filter_avx2(int &nclose,
                                                                    const double *reach_sq)
{
  const double *x = rows<const double>(atom->x);
  const Candidate *candidates = candidates_.data();
  Candidate *close = close_.data();
  std::ptrdiff_t n = nclose;
  int m = 0;
  for (; m + 3 < tabulated_candidates_; m += 4) {
    const Candidate *c = candidates + m;
    Double2 dxy[4];
    double dz[4];
#pragma GCC unroll 4
    for (int lane = 0; lane < 4; lane++) {
      const double *xi = x + c[lane].i3, *xj = x + c[lane].j3;
      Double2 ai, aj;
      std::memcpy(&ai, xi, sizeof ai);
      std::memcpy(&aj, xj, sizeof aj);
      dxy[lane] = aj - ai;
      dz[lane] = xj[2] - xi[2];
    }
    // Lanes in the order 0 2 1 3 (what unpacking the x and y of two pairs gives).
    const Double4 a{dxy[0][0], dxy[0][1], dxy[1][0], dxy[1][1]};
    const Double4 b{dxy[2][0], dxy[2][1], dxy[3][0], dxy[3][1]};
#if defined(__clang__)
    const Double4 dx = __builtin_shufflevector(a, b, 0, 4, 2, 6);
    const Double4 dy = __builtin_shufflevector(a, b, 1, 5, 3, 7);
#else
    typedef long long Index4 __attribute__((vector_size(32)));
    const Double4 dx = __builtin_shuffle(a, b, Index4{0, 4, 2, 6});
    const Double4 dy = __builtin_shuffle(a, b, Index4{1, 5, 3, 7});
#endif
    const Double4 z{dz[0], dz[2], dz[1], dz[3]};
    const Double4 rsq = dx * dx + dy * dy + z * z;
    const double r0 = reach_sq[c[0].k];
    const Double4 reach = c[0].k == c[3].k    // runs of one type pair (sorted)
        ? Double4{r0, r0, r0, r0}
        : Double4{r0, reach_sq[c[2].k], reach_sq[c[1].k], reach_sq[c[3].k]};
    // As the reference loop's rejection. (clang: the builtin here, in the AVX2 function.)
#if defined(__clang__)
    const int kept = ~__builtin_ia32_movmskpd256(reinterpret_cast<Double4>(rsq >= reach));
#else
    const int kept = ~lane_bits(rsq >= reach);
#endif
#pragma GCC unroll 4
    for (int lane = 0; lane < 4; lane++) {
      close[n] = c[lane];
      n += (kept >> (lane == 1 ? 2 : lane == 2 ? 1 : lane)) & 1;    // lanes 0 2 1 3
    }
  }
  nclose = static_cast<int>(n);
  return m;
}

// Atoms [i0, i0 + n m), n = Lanes<R>::count at a time (the reference loop's numbers,
// operation for operation); returns the end. The drag is a coefficient per atom times
// (v - u_inf) and (omega - omega_inf), done on whole rows (x0 y0 z0 x1 | ...). Only u_inf
// needs x, y and z apart: positions transposed in and u_inf back to rows, or with
// xy_shear (Gamma_xy the only nonzero entry, as under the seed's fix deform) none of that,
// u_inf_x = u_lo,x + Gamma_xy (y - y_lo) being read off the rows shifted by one double.
// (The reference loop's u_inf_x adds Gamma_xx dx = Gamma_xz dz = +-0 to Gamma_xy dy, u_inf_y
// and u_inf_z only such zeros: the same numbers.) The displacements are per slot of the
// rows as well: largest_sq takes, per axis, the largest over the slots holding it.
template <class R, bool measure_displacement, bool xy_shear>
RHEO_LUBRICATION_INLINE int PairLubricateBmpolyAvx2::drag_rows(int i0, const DragFlow &flow,
                                                           Vec3 &largest_sq)
{
  using L = Lanes<R>;
  constexpr int n = L::count;
  const double *x = rows<const double>(atom->x);
  const double *v = rows<const double>(atom->v);
  const double *omega = rows<const double>(atom->omega);
  double *f = rows<double>(atom->f);
  double *torque = rows<double>(atom->torque);
  const double *radius = atom->radius;
  const double *x0 = x_at_close_build_.data();
  const double *r0 = radius_at_gathering_.data();
  const auto &g = flow.gradient;
  const R g00 = L::broadcast(g[0][0]), g01 = L::broadcast(g[0][1]), g02 = L::broadcast(g[0][2]);
  const R g11 = L::broadcast(g[1][1]), g12 = L::broadcast(g[1][2]), g22 = L::broadcast(g[2][2]);
  const R lo_x = L::broadcast(flow.lo.x), lo_y = L::broadcast(flow.lo.y), lo_z = L::broadcast(flow.lo.z);
  const R u_x = L::broadcast(flow.u_lo.x), u_y = L::broadcast(flow.u_lo.y), u_z = L::broadcast(flow.u_lo.z);
  R w_a, w_b, w_c;    // omega_inf over the rows of n atoms
  rows_of(L::broadcast(flow.omega_inf.x), L::broadcast(flow.omega_inf.y),
          L::broadcast(flow.omega_inf.z), w_a, w_b, w_c);
  R u_lo_a, u_lo_b, u_lo_c, g_a, g_b, g_c;    // xy_shear: u_lo, and Gamma_xy in the x slots
  rows_of(u_x, u_y, u_z, u_lo_a, u_lo_b, u_lo_c);
  rows_of(g01, R{}, R{}, g_a, g_b, g_c);
  R largest_a{}, largest_b{}, largest_c{};    // per slot of the rows
  decltype(R{} != R{}) radius_changed{};
  // (Read once: for the compiler, the stores below could change them.)
  const int nlocal = atom->nlocal;
  const double viscosity = lub_.viscosity;
  int i = i0;
  for (; i + n - 1 < nlocal; i += n) {
    const double *xi = x + 3 * i;
    const R pa = L::load(xi), pb = L::load(xi + n), pc = L::load(xi + 2 * n);
    R ua, ub, uc;    // u_inf
    if (xy_shear) {
      R ya, yb, yc;
      y_at_x_slots(xi, pc, ya, yb, yc);
      ua = u_lo_a + g_a * (ya - lo_y);
      ub = u_lo_b + g_b * (yb - lo_y);
      uc = u_lo_c + g_c * (yc - lo_y);
    } else {
      R px, py, pz;
      lanes_of_rows(pa, pb, pc, px, py, pz);
      const R dx = px - lo_x, dy = py - lo_y, dz = pz - lo_z;
      rows_of(u_x + (g00 * dx + g01 * dy + g02 * dz), u_y + (g11 * dy + g12 * dz), u_z + g22 * dz,
              ua, ub, uc);
    }
    const R a = L::load(radius + i);
    const auto drag = rheo::lubrication::stokes_drag_coefficients(a, viscosity);
    R ta, tb, tc, ra, rb, rc;
    spread_over_rows(drag.translation, ta, tb, tc);
    spread_over_rows(drag.rotation, ra, rb, rc);
    double *fi = f + 3 * i, *ti = torque + 3 * i;
    const double *vi = v + 3 * i, *wi = omega + 3 * i;
    L::store(fi, L::load(fi) + ta * (L::load(vi) - ua));
    L::store(fi + n, L::load(fi + n) + tb * (L::load(vi + n) - ub));
    L::store(fi + 2 * n, L::load(fi + 2 * n) + tc * (L::load(vi + 2 * n) - uc));
    L::store(ti, L::load(ti) + ra * (L::load(wi) - w_a));
    L::store(ti + n, L::load(ti + n) + rb * (L::load(wi + n) - w_b));
    L::store(ti + 2 * n, L::load(ti + 2 * n) + rc * (L::load(wi + 2 * n) - w_c));
    if (measure_displacement) {
      const double *x0i = x0 + 3 * i;
      const R ea = pa - L::load(x0i), eb = pb - L::load(x0i + n), ec = pc - L::load(x0i + 2 * n);
      largest_a = ea * ea > largest_a ? ea * ea : largest_a;
      largest_b = eb * eb > largest_b ? eb * eb : largest_b;
      largest_c = ec * ec > largest_c ? ec * ec : largest_c;
      radius_changed |= a != L::load(r0 + i);
    }
  }
  if (measure_displacement) {
    double *axes[3] = {&largest_sq.x, &largest_sq.y, &largest_sq.z};
    const R slots[3] = {largest_a, largest_b, largest_c};
    for (int row = 0; row < 3; row++)
      for (int lane = 0; lane < n; lane++) {
        double &d = *axes[(row * n + lane) % 3];
        d = larger(slots[row][lane], d);
      }
    for (int lane = 0; lane < n; lane++)
      if (radius_changed[lane]) largest_sq.x = HUGE_VAL;
  }
  return i;
}

// Four atoms at a time (AVX2).
template <bool measure_displacement>
__attribute__((target("avx2"))) int PairLubricateBmpolyAvx2::drag_avx2(int i0, const DragFlow &flow,
                                                                   Vec3 &largest_sq)
{
  return flow.xy_shear ? drag_rows<Double4, measure_displacement, true>(i0, flow, largest_sq)
                       : drag_rows<Double4, measure_displacement, false>(i0, flow, largest_sq);
}

#if defined(RHEO_LUBRICATION_LANES8)
// Atoms [i0, i0 + 8 m) eight at a time (AVX-512), as drag_avx2; returns the end.
template <bool measure_displacement>
__attribute__((target("avx512f,avx512dq,avx512vl"))) int
PairLubricateBmpolyAvx512::drag_avx512(int i0, const DragFlow &flow, Vec3 &largest_sq)
{
  return flow.xy_shear ? drag_rows<Double8, measure_displacement, true>(i0, flow, largest_sq)
                       : drag_rows<Double8, measure_displacement, false>(i0, flow, largest_sq);
}
#endif

/* ----------------------------------------------------------------------
   the reference loops' vector parts: four lanes, then (AVX-512) eight and four
------------------------------------------------------------------------- */

PairLubricateBmpolyAvx2::PairLubricateBmpolyAvx2(LAMMPS *lmp) : PairLubricateBmpoly(lmp)
{
  close_list_lanes_ = 4;
}

void PairLubricateBmpolyAvx2::init_style()
{
  PairLubricateBmpoly::init_style();
  static_assert(sizeof(rheo::lubrication::PairPrefactors) == (splat_fields - 1) * sizeof(double),
                "PairPrefactors must be ten doubles");
  type_splat_.assign(type_prefactors_.size() * splat_fields * splat_width, 0.0);
  for (size_t k = 0; k < type_prefactors_.size(); k++) {
    double fields[splat_fields];
    std::memcpy(fields, &type_prefactors_[k], sizeof type_prefactors_[k]);
    fields[splat_fields - 1] = type_reach_sq_[k];
    for (int m = 0; m < splat_fields; m++)
      std::fill_n(&type_splat_[(k * splat_fields + m) * splat_width], splat_width, fields[m]);
  }
}

int PairLubricateBmpolyAvx2::close_pairs_in_lanes(int c0)
{
  return close_pairs_avx2(c0, nclose_);
}

int PairLubricateBmpolyAvx2::filter_in_lanes(int &nclose, const double *reach_sq)
{
  return filter_avx2(nclose, reach_sq);
}

int PairLubricateBmpolyAvx2::drag_in_lanes(int i0, const DragFlow &flow, bool measure_displacement,
                                           Vec3 &largest_sq)
{
  return measure_displacement ? drag_avx2<true>(i0, flow, largest_sq)
                              : drag_avx2<false>(i0, flow, largest_sq);
}

#if defined(RHEO_LUBRICATION_LANES8)
PairLubricateBmpolyAvx512::PairLubricateBmpolyAvx512(LAMMPS *lmp) : PairLubricateBmpolyAvx2(lmp)
{
  close_list_lanes_ = 8;
}

int PairLubricateBmpolyAvx512::close_pairs_in_lanes(int c0)
{
  return PairLubricateBmpolyAvx2::close_pairs_in_lanes(close_pairs_avx512(c0, nclose_));
}

int PairLubricateBmpolyAvx512::drag_in_lanes(int i0, const DragFlow &flow,
                                             bool measure_displacement, Vec3 &largest_sq)
{
  const int i = measure_displacement ? drag_avx512<true>(i0, flow, largest_sq)
                                     : drag_avx512<false>(i0, flow, largest_sq);
  return PairLubricateBmpolyAvx2::drag_in_lanes(i, flow, measure_displacement, largest_sq);
}
#endif

#endif    // RHEO_LUBRICATION_LANES
