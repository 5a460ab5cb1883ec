// Unit tests of the pure resistance functions of pair_style lubricate/bmpoly
// (src/lammps/lubrication_resistance.h), against leading-order expressions written out
// here independently from the table of docs/physics.md (Jeffrey & Onishi 1984).
//
// Tolerances: the header and the expressions below evaluate the same formulas in a
// different order, so they agree to a few ulps; 1e-12 relative leaves room for that and
// nothing else. Exact symmetry properties are checked to 1e-13 relative.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "lammps/lubrication_resistance.h"

namespace {
using namespace rheo::lubrication;
constexpr double kPi = 3.14159265358979323846;
constexpr double kEta = 1.0;
constexpr double kHMin = 0.001;
constexpr double kHCut = 0.05;

Settings settings(bool log_terms = true) {
  Settings s;
  s.viscosity = kEta;
  s.h_min = kHMin;
  s.h_cut = kHCut;
  s.log_terms = log_terms;
  return s;
}

// Independent leading-order coefficients (written from the table of docs/physics.md).
struct Expected {
  double x_a, y_a, y_b_i, y_b_j, y_c_11, y_c_12, y_c_22;
};
Expected expected(double ai, double aj, double h) {
  const double b = aj / ai, ib = ai / aj;
  const double log_xi = std::log((ai + aj) / (2 * h));
  const double abar = 2 * ai * aj / (ai + aj);    // harmonic pair radius
  auto yb = [](double b) { return -b * (4 + b) / (5 * std::pow(1 + b, 2)); };
  auto yc11 = [](double b) { return 2 * b / (5 * (1 + b)); };
  Expected e;
  e.x_a = 1.5 * kPi * kEta * abar * abar / h +
          6 * kPi * kEta * ai * b * (1 + 7 * b + b * b) / (5 * std::pow(1 + b, 3)) * log_xi;
  e.y_a = 6 * kPi * kEta * ai * 4 * b * (2 + b + 2 * b * b) / (15 * std::pow(1 + b, 3)) * log_xi;
  e.y_b_i = 4 * kPi * kEta * ai * ai * yb(b) * log_xi;
  e.y_b_j = 4 * kPi * kEta * aj * aj * yb(ib) * log_xi;
  e.y_c_11 = 8 * kPi * kEta * std::pow(ai, 3) * yc11(b) * log_xi;
  e.y_c_12 = kPi * kEta * std::pow(ai + aj, 3) * 4 * b * b / (5 * std::pow(1 + b, 4)) * log_xi;
  e.y_c_22 = 8 * kPi * kEta * std::pow(aj, 3) * yc11(ib) * log_xi;
  return e;
}

void expect_rel(double actual, double want, double rel, const char* what) {
  EXPECT_NEAR(actual, want, rel * std::abs(want) + 1e-300) << what;
}
void expect_vec(Vec3 a, Vec3 b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

// The size ratios of issue 6, both ways round.
const std::vector<std::pair<double, double>> kRadii = {
    {1, 1}, {1, 1.4}, {1.4, 1}, {1, 4}, {4, 1}, {1.4, 1.4}};
const Vec3 kN{0.36, -0.48, 0.8};    // a unit vector (0.36^2 + 0.48^2 + 0.8^2 = 1)

TEST(LubricationResistance, PhysicsMdSqueezeNumbers) {
  // docs/physics.md: (3/2) pi eta abar^2 / h at h = 0.01, eta = 1 is 471, 641, 924 for 1-1,
  // 1-1.4, 1.4-1.4. These three numbers are the 1/xi term only (all three: with the
  // ln(1/xi) term X_A would be 471.2 + 6pi*0.225*ln(100) = 490.7 for 1-1), so they are
  // checked with the log terms off.
  const Settings s = settings(false);
  EXPECT_NEAR(pair_resistance(1, 1, 0.01, s).x_a, 471, 0.5);
  EXPECT_NEAR(pair_resistance(1, 1.4, 0.01, s).x_a, 641, 0.5);
  EXPECT_NEAR(pair_resistance(1.4, 1.4, 0.01, s).x_a, 924, 0.5);
  EXPECT_NEAR(pair_resistance(1, 1, 0.01, s).x_a, 1.5 * kPi / 0.01, 1e-10);
  // With the logs on, the 1-1 value includes 6 pi a (9/40) ln(1/xi).
  EXPECT_NEAR(pair_resistance(1, 1, 0.01, settings()).x_a,
              1.5 * kPi / 0.01 + 6 * kPi * 0.225 * std::log(100.0), 1e-10);
  // X_A at h_min = 0.001 with the seed's eta = 0.1: 474, 645, 928 (logs included).
  Settings seed = settings();
  seed.viscosity = 0.1;
  EXPECT_NEAR(pair_resistance(1, 1, 0.001, seed).x_a, 474, 0.5);
  EXPECT_NEAR(pair_resistance(1, 1.4, 0.001, seed).x_a, 645, 0.5);
  EXPECT_NEAR(pair_resistance(1.4, 1.4, 0.001, seed).x_a, 928, 0.5);
}

TEST(LubricationResistance, CoefficientsEqualLeadingOrderExpressions) {
  for (auto [ai, aj] : kRadii)
    for (double h : {0.002, 0.01, 0.03}) {
      const PairResistance r = pair_resistance(ai, aj, h, settings());
      const Expected e = expected(ai, aj, h);
      expect_rel(r.x_a, e.x_a, 1e-12, "x_a");
      expect_rel(r.y_a, e.y_a, 1e-12, "y_a");
      expect_rel(r.y_b_i, e.y_b_i, 1e-12, "y_b_i");
      expect_rel(r.y_b_j, e.y_b_j, 1e-12, "y_b_j");
      expect_rel(r.y_c_11, e.y_c_11, 1e-12, "y_c_11");
      expect_rel(r.y_c_12, e.y_c_12, 1e-12, "y_c_12");
      expect_rel(r.y_c_22, e.y_c_22, 1e-12, "y_c_22");
    }
}

TEST(LubricationResistance, SqueezeShearRotationLoads) {
  // Loads for pure squeeze, pure shear and pure rotation of i, against the expressions
  // assembled by hand: squeeze F_i = X_A v n; shear F_i = Y_A u_t, T_i = Y_B,i (u_t x n),
  // T_j = Y_B,j (u_t x n); rotation of i: F_i = Y_B,i (w x n), T_i = -Y_C11 w,
  // T_j = -Y_C12 w (w perpendicular to n).
  const Vec3 t{0.8, 0.6, 0.0};    // perpendicular to kN
  const Vec3 t_cross_n = cross(t, kN);
  for (auto [ai, aj] : kRadii) {
    const double h = 0.005;
    const Expected e = expected(ai, aj, h);
    const PairResistance r = pair_resistance(ai, aj, h, settings());
    const double tol = 1e-11 * e.x_a;

    const PairLoads squeeze = pair_loads(r, kN, {-0.3 * kN, {}, {}});
    expect_vec(squeeze.force_i, -0.3 * e.x_a * kN, tol, "squeeze force");
    expect_vec(squeeze.torque_i, {}, tol, "squeeze torque i");
    expect_vec(squeeze.torque_j, {}, tol, "squeeze torque j");

    const PairLoads shear = pair_loads(r, kN, {0.7 * t, {}, {}});
    expect_vec(shear.force_i, 0.7 * e.y_a * t, tol, "shear force");
    expect_vec(shear.torque_i, 0.7 * e.y_b_i * t_cross_n, tol, "shear torque i");
    expect_vec(shear.torque_j, 0.7 * e.y_b_j * t_cross_n, tol, "shear torque j");

    const Vec3 w = 0.4 * t;
    const PairLoads spin_i = pair_loads(r, kN, {{}, w, {}});
    expect_vec(spin_i.force_i, e.y_b_i * cross(w, kN), tol, "rotation force");
    expect_vec(spin_i.torque_i, -e.y_c_11 * w, tol, "rotation torque i");
    expect_vec(spin_i.torque_j, -e.y_c_12 * w, tol, "rotation torque j");
    // Rotation about the line of centres: no lubrication load at this order.
    const PairLoads axial = pair_loads(r, kN, {{}, 2.0 * kN, -1.0 * kN});
    expect_vec(axial.force_i, {}, tol, "axial force");
    expect_vec(axial.torque_i, {}, tol, "axial torque");
  }
}

TEST(LubricationResistance, SwapInvarianceAndThirdLaw) {
  // Swapping i and j (n -> -n, u_j - u_i -> u_i - u_j, omegas exchanged) must give the
  // force on j = -(force on i) and exchange the torques, for every size ratio. The two
  // evaluations use the coefficients seen from each side (beta and 1/beta).
  const PairMotion m{{0.3, -0.2, 0.5}, {0.1, 0.7, -0.4}, {-0.6, 0.2, 0.3}};
  for (auto [ai, aj] : kRadii)
    for (double h : {0.0005, 0.003, 0.02}) {
      const PairLoads ij = pair_loads(pair_resistance(ai, aj, h, settings()), kN, m);
      const PairLoads ji = pair_loads(pair_resistance(aj, ai, h, settings()), -kN,
                                      {-m.relative_velocity, m.omega_j, m.omega_i});
      const double scale = norm(ij.force_i) + norm(ij.torque_i) + norm(ij.torque_j);
      expect_vec(ji.force_i, -ij.force_i, 1e-13 * scale, "F_j = -F_i");
      expect_vec(ji.torque_i, ij.torque_j, 1e-13 * scale, "T_j");
      expect_vec(ji.torque_j, ij.torque_i, 1e-13 * scale, "T_i");
    }
}

TEST(LubricationResistance, GapBelowMinimumUsesMinimumAndCutoffGivesZero) {
  for (auto [ai, aj] : kRadii) {
    const PairResistance at_min = pair_resistance(ai, aj, kHMin, settings());
    for (double h : {0.5 * kHMin, 0.0, -0.01}) {    // overlapping pairs included
      const PairResistance r = pair_resistance(ai, aj, h, settings());
      EXPECT_EQ(r.x_a, at_min.x_a);
      EXPECT_EQ(r.y_a, at_min.y_a);
      EXPECT_EQ(r.y_b_i, at_min.y_b_i);
      EXPECT_EQ(r.y_c_12, at_min.y_c_12);
    }
    for (double h : {kHCut, 1.0001 * kHCut, 1.0}) {
      const PairResistance r = pair_resistance(ai, aj, h, settings());
      EXPECT_EQ(r.x_a, 0);
      EXPECT_EQ(r.y_a, 0);
      EXPECT_EQ(r.y_b_i, 0);
      EXPECT_EQ(r.y_b_j, 0);
      EXPECT_EQ(r.y_c_11, 0);
      EXPECT_EQ(r.y_c_12, 0);
      EXPECT_EQ(r.y_c_22, 0);
    }
    EXPECT_GT(pair_resistance(ai, aj, 0.999 * kHCut, settings()).x_a, 0);
  }
}

TEST(LubricationResistance, FlagLogZeroKeepsOnlyInverseGapSqueeze) {
  const PairResistance r = pair_resistance(1, 1.4, 0.01, settings(false));
  EXPECT_NEAR(r.x_a, 1.5 * kPi * std::pow(2 * 1.4 / 2.4, 2) / 0.01, 1e-10);
  EXPECT_EQ(r.y_a, 0);
  EXPECT_EQ(r.y_b_i, 0);
  EXPECT_EQ(r.y_c_11, 0);
}

TEST(LubricationResistance, RigidTranslationGivesExactlyZero) {
  for (auto [ai, aj] : kRadii) {
    const PairResistance r = pair_resistance(ai, aj, 0.004, settings());
    const PairLoads l = pair_loads(r, kN, {{0, 0, 0}, {}, {}});    // u_j = u_i, no spin
    EXPECT_EQ(l.force_i.x, 0);
    EXPECT_EQ(l.force_i.y, 0);
    EXPECT_EQ(l.force_i.z, 0);
    EXPECT_EQ(norm(l.torque_i), 0);
    EXPECT_EQ(norm(l.torque_j), 0);
  }
}

// A pair rotating rigidly with Omega: u_k = Omega x x_k, omega_i = omega_j = Omega.
PairLoads rigid_rotation(double ai, double aj, double h, Vec3 omega) {
  const Vec3 xi{0.2, -1.0, 0.5};
  const Vec3 xj = xi + (ai + aj + h) * kN;
  const Vec3 du = cross(omega, xj) - cross(omega, xi);
  return pair_loads(pair_resistance(ai, aj, h, settings()), kN, {du, omega, omega});
}

TEST(LubricationResistance, RigidRotationResidualIsLinearInGap) {
  // To leading order a rigidly rotating pair feels nothing: the O(1) parts of Y_A (a_i +
  // a_j) + Y_B,i + Y_B,j and of Y_B,i (a_i + a_j) + Y_C11 + Y_C12 cancel exactly for every
  // beta. What is left is F_i = Y_A h (Omega x n) and T_i = -Y_B,i h Omega_perp: the
  // residual divided by ln(1/xi) (the common gap dependence of the log coefficients) is a
  // straight line through the origin in h. Fit it over several gaps and check intercept,
  // slope and linearity; compare with the O(1) load of a non-rigid rotation.
  const Vec3 omega{0.3, 0.9, -0.2};
  const Vec3 omega_perp = omega - dot(omega, kN) * kN;
  for (auto [ai, aj] : kRadii) {
    std::vector<double> hs, fy, ty;
    for (double h : {0.002, 0.004, 0.008, 0.016, 0.032}) {
      const PairLoads l = rigid_rotation(ai, aj, h, omega);
      const double log_xi = std::log((ai + aj) / (2 * h));
      hs.push_back(h);
      fy.push_back(norm(l.force_i) / log_xi);
      ty.push_back(norm(l.torque_i) / log_xi);
    }
    auto fit = [&](const std::vector<double>& y, double& slope, double& intercept,
                   double& worst) {
      const double n = hs.size();
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (size_t k = 0; k < hs.size(); k++) {
        sx += hs[k], sy += y[k], sxx += hs[k] * hs[k], sxy += hs[k] * y[k];
      }
      slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      intercept = (sy - slope * sx) / n;
      worst = 0;
      for (size_t k = 0; k < hs.size(); k++)
        worst = std::max(worst, std::abs(y[k] - slope * hs[k] - intercept));
    };
    double slope, intercept, worst;
    fit(fy, slope, intercept, worst);
    // Slope from the coefficients: 6 pi eta a_i Y^A_11[log] |Omega x n|.
    const double b = aj / ai;
    const double ya = 6 * kPi * kEta * ai * 4 * b * (2 + b + 2 * b * b) / (15 * std::pow(1 + b, 3));
    EXPECT_NEAR(slope, ya * norm(cross(omega, kN)), 1e-9 * slope);
    EXPECT_NEAR(intercept, 0, 1e-9 * slope * 0.032);
    EXPECT_LT(worst, 1e-9 * slope * 0.032);
    fit(ty, slope, intercept, worst);
    const double yb = 4 * kPi * kEta * ai * ai * b * (4 + b) / (5 * (1 + b) * (1 + b));
    EXPECT_NEAR(slope, yb * norm(omega_perp), 1e-9 * slope);
    EXPECT_NEAR(intercept, 0, 1e-9 * slope * 0.032);
    EXPECT_LT(worst, 1e-9 * slope * 0.032);

    // Leading order: the residual at h = 0.002 is tiny next to the load of the same
    // spin on i alone (O(1) coefficient, not O(h)).
    const PairLoads spin =
        pair_loads(pair_resistance(ai, aj, 0.002, settings()), kN, {{}, omega, {}});
    EXPECT_LT(norm(rigid_rotation(ai, aj, 0.002, omega).force_i),
              0.01 * norm(spin.force_i));
  }
}

TEST(LubricationResistance, StokesDragAndStresslet) {
  const DragLoads d = stokes_drag(1.4, 0.1, {0.2, -0.1, 0.3}, {0, 0, 0.5});
  expect_vec(d.force, -(6 * kPi * 0.1 * 1.4) * Vec3{0.2, -0.1, 0.3}, 1e-15, "drag");
  expect_vec(d.torque, -(8 * kPi * 0.1 * std::pow(1.4, 3)) * Vec3{0, 0, 0.5}, 1e-15, "torque");
  // Summed over particles the stresslet (20/3) pi eta a^3 is 5 eta per unit particle
  // volume: sigma_xy = 5 phi eta E_xy = 2.5 phi eta gammadot (Einstein).
  EXPECT_NEAR(stresslet_coefficient(1.4, 0.1) / (4.0 / 3.0 * kPi * std::pow(1.4, 3)), 0.5,
              1e-15);
}

// log_positive replaces std::log in ln(1/xi) = ln((a_i + a_j) / 2) - ln h, whose argument
// h lies in [h_min, h_cut] (clamped); earlier ln((a_i + a_j) / (2h)) itself, in
// [(a_i + a_j)/(2 h_cut), (a_i + a_j)/(2 h_min)]: both ranges are checked.
// Bound: the atanh series is cut after s^17 with |s| <= 3 - 2 sqrt(2), a truncation below
// z^9 / (19 (1 - z)) = 9.0e-16 relative to ln m (z = s^2; checked below); with the
// rounding of its ~15 operations and std::log's own error (< 1 ulp) the two differ by
// less than 2e-15 relative (measured: 1.2e-15 next to m = sqrt 2, 2.6e-16 for the
// arguments of the seed's radii and gaps). A change of that size in ln(1/xi) is far below
// the model's own accuracy; results move at round-off level only.
TEST(LubricationResistance, LogPositiveMatchesStdLog) {
  const double z = std::pow(3 - 2 * std::sqrt(2.0), 2);
  EXPECT_LT(std::pow(z, 9) / (19 * (1 - z)), 1e-15);
  constexpr double kRel = 2e-15;
  auto check = [&](double x) {
    const double want = std::log(x);
    EXPECT_NEAR(log_positive(x), want, kRel * std::abs(want)) << "x = " << x;
  };
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0, 1);
  // The arguments of ln(1/xi): radii 0.5 to 4 (a_i + a_j from 1 to 8), gaps h_min to
  // h_cut of the tests and the seed, and a wider gap range, log-uniform.
  for (int n = 0; n < 300000; n++) check(std::exp(std::log(1 / (2 * kHCut)) + u(rng) * std::log(800.0)));
  for (int n = 0; n < 100000; n++) check(1 / 0.2 + u(rng) * (8 / 1e-4 - 1 / 0.2));
  // The gaps themselves, h_min / 10 to 10 h_cut, log-uniform.
  for (int n = 0; n < 100000; n++) check(kHMin / 10 * std::exp(u(rng) * std::log(100 * kHCut / kHMin)));
  // Any positive normal number, and the neighbourhood of 1 (ln x -> 0, relative bound).
  for (int n = 0; n < 100000; n++) check(std::exp((u(rng) - 0.5) * 1400));
  for (int n = 0; n < 100000; n++) check(0.5 + 1.5 * u(rng));
  for (int n = 0; n < 100000; n++) check(1 + (u(rng) - 0.5) * 1e-6);
  // Where the reduction switches (m = sqrt(1/2), sqrt 2) and binade edges, ulp by ulp.
  for (double edge : {std::sqrt(0.5), std::sqrt(2.0), 1.0, 2.0, 0.5, 1024.0, 1400.0}) {
    double x = edge;
    for (int n = 0; n < 2000; n++) x = std::nextafter(x, 0.0);
    for (int n = 0; n < 4000; n++, x = std::nextafter(x, 2 * edge)) check(x);
  }
  for (int k = -1022; k <= 1023; k++) check(std::ldexp(1.0, k));
  EXPECT_EQ(log_positive(1.0), 0.0);
  check(DBL_MIN);
  check(DBL_MAX);
  // Outside the positive normal range it is std::log.
  EXPECT_EQ(log_positive(DBL_MIN / 8), std::log(DBL_MIN / 8));
  EXPECT_EQ(log_positive(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(log_positive(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(log_positive(-1.0)));
  EXPECT_TRUE(std::isnan(log_positive(std::nan(""))));
}

#if defined(RHEO_LUBRICATION_LANES)
// Four lanes (the pair style's AVX2 loop) give the double version's numbers bit for bit.
__attribute__((target("avx2,fma"))) void expect_lanes_match(const std::vector<double>& gaps) {
  const PairPrefactors p = pair_prefactors(1.4, 1, settings());
  for (size_t g = 0; g + 3 < gaps.size(); g += 4) {
    const Double4 gap{gaps[g], gaps[g + 1], gaps[g + 2], gaps[g + 3]};
    const PairPrefactorsT<Double4> p4{
        Double4{} + p.half_radius_sum, Double4{} + p.xa_inverse_gap, Double4{} + p.xa_log,
        Double4{} + p.ya_log,          Double4{} + p.yb_i_log,       Double4{} + p.yb_j_log,
        Double4{} + p.yc11_log,        Double4{} + p.yc12_log,       Double4{} + p.yc22_log,
        Double4{} + p.log_half_radius_sum};
    const Double4 x = 1.7 / (gap + 0.02);    // positive: gaps are above -0.01
    const Double4 log4 = log_positive(x);
    const auto r4 = close_pair_resistance(p4, gap, settings());
    const Vec3T<Double4> n{Double4{} + kN.x, Double4{} + kN.y, Double4{} + kN.z};
    const Vec3T<Double4> du{gap * 3.0, gap - 0.2, Double4{} + 0.4};
    const Vec3T<Double4> wi{Double4{} + 0.1, gap * -7.0, Double4{} + 0.3};
    const Vec3T<Double4> wj{gap + 0.5, Double4{} - 0.6, gap * gap};
    const auto l4 = pair_loads(r4, n, {du, wi, wj});
    for (int lane = 0; lane < 4; lane++) {
      const double h = gap[lane];
      EXPECT_EQ(log4[lane], log_positive(1.7 / (h + 0.02)));
      const PairResistance r = resistance_at_gap(p, h, settings());
      EXPECT_EQ(r4.x_a[lane], r.x_a);
      EXPECT_EQ(r4.y_c_22[lane], r.y_c_22);
      const PairLoads l = pair_loads(r, kN, {{h * 3.0, h - 0.2, 0.4}, {0.1, h * -7.0, 0.3},
                                             {h + 0.5, -0.6, h * h}});
      EXPECT_EQ(l4.force_i.x[lane], l.force_i.x);
      EXPECT_EQ(l4.force_i.z[lane], l.force_i.z);
      EXPECT_EQ(l4.torque_i.y[lane], l.torque_i.y);
      EXPECT_EQ(l4.torque_j.x[lane], l.torque_j.x);
    }
  }
}

TEST(LubricationResistance, FourLanesMatchDoubleBitForBit) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))
    GTEST_SKIP() << "no AVX2 and FMA on this CPU";
  std::vector<double> gaps;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.01, kHCut);    // clamped and open gaps
  for (int n = 0; n < 4000; n++) gaps.push_back(u(rng));
  expect_lanes_match(gaps);
}
#endif

#if defined(RHEO_LUBRICATION_LANES8)
// Eight lanes (the pair style's AVX-512 loop) likewise, every coefficient and load. (This
// file is compiled with -ffp-contract=off, as the pair style's source: the only fused
// multiply-adds are the written ones.)
__attribute__((target("avx512f,avx512dq,avx512vl"))) void expect_eight_lanes_match(
    const std::vector<double>& gaps, double ai, double aj) {
  const PairPrefactors p = pair_prefactors(ai, aj, settings());
  const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (size_t g = 0; g + 7 < gaps.size(); g += 8) {
    Double8 gap;
    for (int lane = 0; lane < 8; lane++) gap[lane] = gaps[g + lane];
    const PairPrefactorsT<Double8> p8{
        Double8{} + p.half_radius_sum, Double8{} + p.xa_inverse_gap, Double8{} + p.xa_log,
        Double8{} + p.ya_log,          Double8{} + p.yb_i_log,       Double8{} + p.yb_j_log,
        Double8{} + p.yc11_log,        Double8{} + p.yc12_log,       Double8{} + p.yc22_log,
        Double8{} + p.log_half_radius_sum};
    const Double8 x = 1.7 / (gap + 0.02);    // positive: gaps are above -0.01
    const Double8 log8 = log_positive(x);
    const auto r8 = close_pair_resistance(p8, gap, settings());
    const Vec3T<Double8> n{Double8{} + kN.x, Double8{} + kN.y, Double8{} + kN.z};
    const Vec3T<Double8> du{gap * 3.0, gap - 0.2, Double8{} + 0.4};
    const Vec3T<Double8> wi{Double8{} + 0.1, gap * -7.0, Double8{} + 0.3};
    const Vec3T<Double8> wj{gap + 0.5, Double8{} - 0.6, gap * gap};
    const auto l8 = pair_loads(r8, n, {du, wi, wj});
    const auto drag8 = stokes_drag_coefficients(gap + 1.0, kEta);
    for (int lane = 0; lane < 8; lane++) {
      const double h = gap[lane];
      EXPECT_TRUE(same(log8[lane], log_positive(1.7 / (h + 0.02)))) << "h = " << h;
      const PairResistance r = resistance_at_gap(p, h, settings());
      const double want_r[7] = {r.x_a, r.y_a, r.y_b_i, r.y_b_j, r.y_c_11, r.y_c_12, r.y_c_22};
      const Double8 got_r[7] = {r8.x_a, r8.y_a, r8.y_b_i, r8.y_b_j, r8.y_c_11, r8.y_c_12, r8.y_c_22};
      for (int k = 0; k < 7; k++) EXPECT_TRUE(same(got_r[k][lane], want_r[k])) << "h = " << h << ", k = " << k;
      const PairLoads l = pair_loads(r, kN, {{h * 3.0, h - 0.2, 0.4}, {0.1, h * -7.0, 0.3},
                                             {h + 0.5, -0.6, h * h}});
      const Vec3 want_l[3] = {l.force_i, l.torque_i, l.torque_j};
      const Vec3T<Double8> got_l[3] = {l8.force_i, l8.torque_i, l8.torque_j};
      for (int k = 0; k < 3; k++) {
        EXPECT_TRUE(same(got_l[k].x[lane], want_l[k].x)) << "h = " << h << ", load " << k;
        EXPECT_TRUE(same(got_l[k].y[lane], want_l[k].y)) << "h = " << h << ", load " << k;
        EXPECT_TRUE(same(got_l[k].z[lane], want_l[k].z)) << "h = " << h << ", load " << k;
      }
      const auto drag = stokes_drag_coefficients(h + 1.0, kEta);
      EXPECT_TRUE(same(drag8.translation[lane], drag.translation));
      EXPECT_TRUE(same(drag8.rotation[lane], drag.rotation));
    }
  }
  // Lanes outside the positive normal range: std::log lane by lane, the others as above.
  const Double8 odd{0.0, -1.0, DBL_MIN / 8, std::numeric_limits<double>::infinity(), 2.5,
                    DBL_MIN, DBL_MAX, 1e-3};
  const Double8 log_odd = log_positive(odd);
  for (int lane = 0; lane < 8; lane++)
    EXPECT_TRUE(same(log_odd[lane], log_positive(odd[lane])) ||
                (std::isnan(log_odd[lane]) && std::isnan(log_positive(odd[lane]))))
        << "x = " << odd[lane];
}

TEST(LubricationResistance, EightLanesMatchDoubleBitForBit) {
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq") ||
      !__builtin_cpu_supports("avx512vl"))
    GTEST_SKIP() << "no AVX-512 F/DQ/VL on this CPU";
  std::vector<double> gaps;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-0.01, kHCut);    // clamped and open gaps
  for (int n = 0; n < 8000; n++) gaps.push_back(u(rng));
  for (const auto& [ai, aj] : kRadii) expect_eight_lanes_match(gaps, ai, aj);
}
#endif

}  // namespace
