#include "analysis/thickening_state.h"

#include <cmath>
#include <functional>
#include <limits>

namespace rheo::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The ln s where f(ln s) - 1 changes sign between a and b (f(a) and f(b) on either side).
double crossing(const std::function<double(double)>& f, double a, double b) {
  const bool a_below = f(a) < 1;
  for (int k = 0; k < 200 && b - a > 1e-10; ++k) {
    const double m = 0.5 * (a + b);
    ((f(m) < 1) == a_below ? a : b) = m;
  }
  return 0.5 * (a + b);
}

}  // namespace

double local_thickening_slope(double phi, double s, const WyartCatesParameters& p) {
  if (!(s > 0) || !std::isfinite(s) || !std::isfinite(phi)) return kNaN;
  const double x = std::pow(p.s_star / s, p.beta);
  const double phi_j = wyart_cates_phi_j(s, p);
  // 1 - phi/phi_J as in the fit, keeping its digits just below phi_mu.
  const double gap = ((p.phi_mu - phi) - (p.phi_0 - p.phi_mu) * std::expm1(-x)) / phi_j;
  if (!(gap > 0)) return kInf;
  const double x_e = x < 745 ? x * std::exp(-x) : 0.0;  // x e^-x underflows to 0 anyway
  return 2 * (phi / (phi_j * phi_j)) * (p.phi_0 - p.phi_mu) * p.beta * x_e / gap;
}

DstStressRange dst_stress_range(double phi, const WyartCatesParameters& p) {
  DstStressRange r;
  if (!(p.phi_mu < p.phi_0) || !(phi > 0) || !(phi < p.phi_0)) return r;
  // The slope rises to its maximum (or to +infinity at the jamming stress) and falls after
  // it: one crossing of 1 on each side, bracketed by the maximum and the ends of ln x in
  // [-36, 6] (ln s = ln s* - ln x / beta), as max_thickening_slope scans.
  const ThickeningSlope max = max_thickening_slope(phi, p);
  if (!(max.slope >= 1) || !(max.stress > 0)) return r;
  const auto slope = [&](double ln_s) { return local_thickening_slope(phi, std::exp(ln_s), p); };
  const double ln_s_lo = std::log(p.s_star) - 6 / p.beta;
  const double ln_s_hi = std::log(p.s_star) + 36 / p.beta;
  const double ln_peak = std::log(max.stress);
  r.dst = true;
  r.low = slope(ln_s_lo) < 1 ? std::exp(crossing(slope, ln_s_lo, ln_peak)) : std::exp(ln_s_lo);
  if (std::isinf(max.slope)) {
    r.high = max.stress;  // the jamming stress: shear jammed above
  } else {
    r.high = slope(ln_s_hi) < 1 ? std::exp(crossing(slope, ln_peak, ln_s_hi)) : kInf;
  }
  return r;
}

}  // namespace rheo::analysis
