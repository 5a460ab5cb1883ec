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
  const auto slope = [&](double ln_s) {
    return local_thickening_slope(phi, std::exp(ln_s), p);
  };
  // ln s = ln s* - ln x / beta over ln x in [-36, 6], increasing s.
  constexpr int kGrid = 421;
  const double ln_s_lo = std::log(p.s_star) - 6 / p.beta;
  const double ln_s_hi = std::log(p.s_star) + 36 / p.beta;
  const double step = (ln_s_hi - ln_s_lo) / (kGrid - 1);
  bool inside = !(slope(ln_s_lo) < 1);
  if (inside) r = {true, std::exp(ln_s_lo), kInf};
  for (int k = 1; k < kGrid; ++k) {
    const double a = ln_s_lo + (k - 1) * step, b = a + step;
    const double current = slope(b);
    if (!inside && !(current < 1)) {
      if (!r.dst) r = {true, std::exp(crossing(slope, a, b)), kInf};
      inside = true;
    } else if (inside && current < 1) {
      r.high = std::exp(crossing(slope, a, b));
      inside = false;
    }
    if (inside && current == kInf) break;  // jammed from here on: high below
  }
  if (r.dst && phi > p.phi_mu) {
    // The jamming stress, phi_J(s) = phi: f = (phi_0 - phi)/(phi_0 - phi_mu).
    const double f = (p.phi_0 - phi) / (p.phi_0 - p.phi_mu);
    r.high = p.s_star * std::pow(-std::log(f), -1.0 / p.beta);
  }
  return r;
}

}  // namespace rheo::analysis
