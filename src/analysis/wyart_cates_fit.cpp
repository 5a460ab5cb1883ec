#include "analysis/wyart_cates_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include "analysis/least_squares.h"

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const std::vector<std::string> kNames = {"A", "phi_0", "phi_mu", "s_star", "beta"};

WyartCatesParameters from_vector(const std::vector<double>& v) {
  return {v[0], v[1], v[2], v[3], v[4]};
}

// ---- point selection -------------------------------------------------------------------

double at(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : kNaN; }

struct Selection {
  std::vector<std::size_t> used;
  std::vector<ExcludedPoint> excluded;
};

Selection select_points(const WyartCatesData& d) {
  Selection s;
  for (std::size_t i = 0; i < d.phi.size(); ++i) {
    const double phi = d.phi[i], st = at(d.stress, i), y = at(d.eta_r, i);
    const double e = at(d.eta_r_sigma, i);
    std::string reason;
    if (i < d.exclusion.size() && !d.exclusion[i].empty()) reason = "flagged: " + d.exclusion[i];
    else if (!std::isfinite(phi) || !std::isfinite(st) || !std::isfinite(y) ||
             !std::isfinite(e))
      reason = "non-finite";
    else if (!(phi > 0)) reason = "non-positive phi";
    else if (!(st > 0)) reason = "non-positive stress";
    else if (!(y > 0)) reason = "non-positive value";
    else if (!(e > 0)) reason = "non-positive error";
    if (reason.empty()) s.used.push_back(i);
    else s.excluded.push_back({i, reason});
  }
  return s;
}

std::size_t distinct_phi(const WyartCatesData& d, const std::vector<std::size_t>& used) {
  std::set<long long> keys;
  for (std::size_t i : used) keys.insert(std::llround(d.phi[i] * 1e9));
  return keys.size();
}

// ---- the fit problem -------------------------------------------------------------------

// The used points, with the model evaluated by point index (x_i = i): the law has two
// independent variables, the minimiser one.
struct Problem {
  LeastSquaresProblem lsq;
  std::vector<double> phi, stress, stress_sigma;
  bool unit_amplitude = false;
};

std::vector<double> full_theta(const Problem& p, const std::vector<double>& theta) {
  if (!p.unit_amplitude) return theta;
  std::vector<double> full = {1.0};
  full.insert(full.end(), theta.begin(), theta.end());
  return full;
}

Problem make_problem(const WyartCatesData& d, const std::vector<std::size_t>& used,
                     WyartCatesLaw law) {
  Problem p;
  p.unit_amplitude = law == WyartCatesLaw::kUnitAmplitude;
  double phi_max = 0;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const std::size_t i = used[k];
    p.phi.push_back(d.phi[i]);
    p.stress.push_back(d.stress[i]);
    const double se = at(d.stress_sigma, i);
    p.stress_sigma.push_back(std::isfinite(se) && se > 0 ? se : 0.0);
    p.lsq.x.push_back(static_cast<double>(k));
    p.lsq.y.push_back(d.eta_r[i]);
    p.lsq.sigma.push_back(d.eta_r_sigma[i]);
    phi_max = std::max(phi_max, d.phi[i]);
  }
  // phi_0 above every phi: at low stress every point flows. phi_mu is only kept positive;
  // a point beyond phi_J(s) gives a non-finite model, which the minimiser steps away from.
  if (!p.unit_amplitude) p.lsq.parameters.push_back({"A", 1.0, Bound::kPositive, 0});
  p.lsq.parameters.push_back({"phi_0", phi_max + 0.01, Bound::kAbove, phi_max});
  p.lsq.parameters.push_back({"phi_mu", phi_max, Bound::kPositive, 0});
  p.lsq.parameters.push_back({"s_star", 1.0, Bound::kPositive, 0});
  p.lsq.parameters.push_back({"beta", 1.0, Bound::kPositive, 0});
  const auto phi = p.phi, stress = p.stress;
  const bool unit = p.unit_amplitude;
  p.lsq.model = [phi, stress, unit](double x, const std::vector<double>& t) {
    const std::size_t i = static_cast<std::size_t>(x);
    const WyartCatesParameters w = unit ? WyartCatesParameters{1.0, t[0], t[1], t[2], t[3]}
                                        : WyartCatesParameters{t[0], t[1], t[2], t[3], t[4]};
    return wyart_cates_eta_r(phi[i], stress[i], w);
  };
  return p;
}

double chi2_at(const Problem& p, const std::vector<double>& theta) {
  double chi2 = 0;
  for (std::size_t i = 0; i < p.lsq.x.size(); ++i) {
    const double r = (p.lsq.model(p.lsq.x[i], theta) - p.lsq.y[i]) / p.lsq.sigma[i];
    chi2 += r * r;
  }
  return std::isfinite(chi2) ? chi2 : kInf;
}

// d ln eta_r / d ln s at one point, by central differences in ln s.
double log_slope(double phi, double s, const WyartCatesParameters& w) {
  const double h = 1e-5;
  const double up = wyart_cates_eta_r(phi, s * std::exp(h), w);
  const double down = wyart_cates_eta_r(phi, s * std::exp(-h), w);
  return (std::log(up) - std::log(down)) / (2 * h);
}

// Starting points. For a given A each point gives its own jamming fraction,
// phi_J,i = phi_i / (1 - (eta_i/A)^-1/2); for given s*, beta the law phi_J = phi_0 (1 - f)
// + phi_mu f is then linear in phi_0, phi_mu. Scan s* over the measured stresses and a few
// beta, solve the 2x2 system, keep the starts with the lowest chi2 of eta_r.
std::vector<std::vector<double>> starts_for(const Problem& p, double amplitude) {
  const std::size_t n = p.phi.size();
  double phi_max = 0, s_min = kInf, s_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    phi_max = std::max(phi_max, p.phi[i]);
    s_min = std::min(s_min, p.stress[i]);
    s_max = std::max(s_max, p.stress[i]);
  }
  std::vector<double> pj(n, kNaN), wj(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double y = p.lsq.y[i] / amplitude;
    if (!(y > 1)) continue;
    const double r = 1.0 / std::sqrt(y);
    pj[i] = p.phi[i] / (1 - r);
    const double spj = p.phi[i] / ((1 - r) * (1 - r)) * r / (2 * p.lsq.y[i]) * p.lsq.sigma[i];
    wj[i] = 1.0 / (spj * spj);
  }
  std::vector<std::pair<double, std::vector<double>>> scored;
  const int n_s = 16;
  for (int a = 0; a < n_s; ++a) {
    const double s_star = s_min * std::pow(s_max / s_min, a / double(n_s - 1));
    for (double beta : {0.5, 0.75, 1.0, 1.5, 2.0, 3.0}) {
      double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!(wj[i] > 0)) continue;
        const double f = std::exp(-std::pow(s_star / p.stress[i], beta));
        const double g0 = 1 - f, g1 = f;
        a11 += wj[i] * g0 * g0;
        a12 += wj[i] * g0 * g1;
        a22 += wj[i] * g1 * g1;
        b1 += wj[i] * g0 * pj[i];
        b2 += wj[i] * g1 * pj[i];
      }
      const double det = a11 * a22 - a12 * a12;
      if (!(std::abs(det) > 1e-300 * (a11 * a22))) continue;
      double phi_0 = (a22 * b1 - a12 * b2) / det, phi_mu = (a11 * b2 - a12 * b1) / det;
      phi_0 = std::max(phi_0, phi_max + 1e-4);
      if (!(phi_mu > 0)) continue;
      std::vector<double> theta = {amplitude, phi_0, phi_mu, s_star, beta};
      if (p.unit_amplitude) theta.erase(theta.begin());
      const double chi2 = chi2_at(p, theta);
      if (std::isfinite(chi2)) scored.push_back({chi2, theta});
    }
  }
  std::sort(scored.begin(), scored.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::vector<double>> starts;
  for (std::size_t k = 0; k < scored.size() && k < 4; ++k) starts.push_back(scored[k].second);
  return starts;
}

// A from the lowest-stress point of each phi (the frictionless branch), by the tool's
// Maron-Pierce fit; 1 when that fails.
double amplitude_start(const WyartCatesData& d, const std::vector<std::size_t>& used) {
  std::vector<std::pair<long long, std::size_t>> lowest;  // phi key -> index
  for (std::size_t i : used) {
    const long long key = std::llround(d.phi[i] * 1e9);
    auto it = std::find_if(lowest.begin(), lowest.end(),
                           [key](const auto& e) { return e.first == key; });
    if (it == lowest.end()) lowest.push_back({key, i});
    else if (d.stress[i] < d.stress[it->second]) it->second = i;
  }
  FitData low;
  for (const auto& e : lowest) {
    low.x.push_back(d.phi[e.second]);
    low.y.push_back(d.eta_r[e.second]);
    low.sigma.push_back(d.eta_r_sigma[e.second]);
  }
  const FitResult mp = fit_maron_pierce(low);
  return mp.converged ? mp.value("A") : 1.0;
}

LeastSquaresSolution best_of(LeastSquaresProblem prob,
                             const std::vector<std::vector<double>>& starts) {
  LeastSquaresSolution best;
  best.message = "no starting point where the law is finite at every point";
  for (const auto& start : starts) {
    for (std::size_t k = 0; k < start.size(); ++k) prob.parameters[k].initial = start[k];
    LeastSquaresSolution s = solve_least_squares(prob);
    if (s.converged && (!best.converged || s.chi2 < best.chi2)) best = std::move(s);
    else if (!best.converged && !s.converged) best = std::move(s);
  }
  return best;
}

// Effective variance (Orear 1982), as the Boyer friction fit: an error in the measured
// stress moves the point along the law, adding (d eta_r/d s sigma_s)^2 to its variance.
void apply_effective_variance(Problem& p, const std::vector<double>& base_sigma,
                              const std::vector<double>& theta) {
  const WyartCatesParameters w = from_vector(full_theta(p, theta));
  for (std::size_t i = 0; i < p.phi.size(); ++i) {
    const double ss = p.stress_sigma[i];
    if (!(ss > 0)) continue;
    const double eta = wyart_cates_eta_r(p.phi[i], p.stress[i], w);
    const double slope = eta * log_slope(p.phi[i], p.stress[i], w) / p.stress[i];
    if (!std::isfinite(slope)) continue;
    p.lsq.sigma[i] = std::sqrt(base_sigma[i] * base_sigma[i] + slope * slope * ss * ss);
  }
}

WyartCatesFit failed(WyartCatesLaw law, const Selection& sel, const std::string& message) {
  WyartCatesFit r;
  r.law = law;
  r.parameter_names = kNames;
  r.values.assign(kNames.size(), kNaN);
  r.std_errors.assign(kNames.size(), kNaN);
  r.fixed.assign(kNames.size(), false);
  r.fixed[0] = law == WyartCatesLaw::kUnitAmplitude;
  r.chi2 = r.chi2_per_dof = kNaN;
  r.used = sel.used;
  r.excluded = sel.excluded;
  r.message = message;
  return r;
}

std::size_t index_of(const WyartCatesFit& r, std::string_view name) {
  for (std::size_t k = 0; k < r.parameter_names.size(); ++k)
    if (r.parameter_names[k] == name) return k;
  throw std::out_of_range("fit has no parameter " + std::string(name));
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// ---- the steepest slope ------------------------------------------------------------------

// With x = (s*/s)^beta, u = ln x, the thickening happens for u within [-36, 6]: below, f
// is 1 to round-off; above, f < e^-400. The slope varies on a scale of 1 in u (its factor
// x e^-x), so a grid step of 0.2 brackets the maximum for the golden section.
double slope_at_u(double phi, double u, const WyartCatesParameters& p) {
  const double s = p.s_star * std::exp(-u / p.beta);
  return log_slope(phi, s, p);
}

ThickeningSlope max_over_stress(double phi, const WyartCatesParameters& p) {
  const double u_lo = -36, u_hi = 6;
  const int n = 210;
  int best = 0;
  double best_slope = -kInf;
  for (int k = 0; k <= n; ++k) {
    const double sl = slope_at_u(phi, u_lo + (u_hi - u_lo) * k / n, p);
    if (sl > best_slope) best_slope = sl, best = k;
  }
  // Golden section between the grid neighbours of the best grid point.
  double a = u_lo + (u_hi - u_lo) * std::max(best - 1, 0) / n;
  double b = u_lo + (u_hi - u_lo) * std::min(best + 1, n) / n;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = slope_at_u(phi, c, p), fd = slope_at_u(phi, d, p);
  for (int it = 0; it < 80 && b - a > 1e-10; ++it) {
    if (fc > fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a);
      fc = slope_at_u(phi, c, p);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a);
      fd = slope_at_u(phi, d, p);
    }
  }
  double u = 0.5 * (a + b), sl = slope_at_u(phi, u, p);
  if (!(sl >= best_slope)) {  // a flat top at the grid's end: keep the grid point
    u = u_lo + (u_hi - u_lo) * best / n;
    sl = best_slope;
  }
  return {sl, p.s_star * std::exp(-u / p.beta)};
}

// The phi_DST of one parameter set, without errors.
DstOnset onset_of(const WyartCatesParameters& p) {
  DstOnset r;
  if (!(p.phi_0 > 0) || !(p.phi_mu > 0) || !(p.s_star > 0) || !(p.beta > 0)) {
    r.message = "parameters out of range";
    return r;
  }
  if (!(p.phi_mu < p.phi_0)) {
    r.message = "phi_mu >= phi_0: the law does not thicken";
    return r;
  }
  // The steepest slope grows with phi at every stress (phi/phi_J over 1 - phi/phi_J), so
  // bisection finds where it crosses 1. Just below phi_mu it tends to 2 beta at s -> inf:
  // for beta <= 1/2 the flow curve turns only by jamming, at phi_mu itself.
  double lo = 0, hi = p.phi_mu * (1 - 1e-12);
  if (max_over_stress(hi, p).slope < 1) {
    r.found = true;
    r.phi = p.phi_mu;
    r.stress = kInf;
    r.message = "the slope reaches 1 only by shear jamming at phi_mu (beta <= 1/2)";
    return r;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (max_over_stress(mid, p).slope >= 1 ? hi : lo) = mid;
  }
  r.found = true;
  r.phi = hi;
  r.stress = max_over_stress(hi, p).stress;
  r.message = "converged";
  return r;
}

}  // namespace

std::string to_string(WyartCatesLaw law) {
  switch (law) {
    case WyartCatesLaw::kMaronPierce: return "maron-pierce";
    case WyartCatesLaw::kUnitAmplitude: return "unit-amplitude";
  }
  return "unknown";
}

std::optional<WyartCatesLaw> parse_wyart_cates_law(std::string_view name) {
  for (WyartCatesLaw l : {WyartCatesLaw::kMaronPierce, WyartCatesLaw::kUnitAmplitude})
    if (to_string(l) == name) return l;
  return std::nullopt;
}

double WyartCatesFit::value(std::string_view name) const {
  return values.at(index_of(*this, name));
}
double WyartCatesFit::error(std::string_view name) const {
  return std_errors.at(index_of(*this, name));
}
WyartCatesParameters WyartCatesFit::parameters() const {
  if (!converged || values.size() != kWyartCatesParameterCount)
    return {kNaN, kNaN, kNaN, kNaN, kNaN};
  return from_vector(values);
}

double wyart_cates_fraction_frictional(double s, const WyartCatesParameters& p) {
  return std::exp(-std::pow(p.s_star / s, p.beta));
}

double wyart_cates_phi_j(double s, const WyartCatesParameters& p) {
  // phi_mu + (phi_0 - phi_mu)(1 - f), with 1 - f = -expm1(-x): accurate where f -> 1, which
  // is where phi_J - phi decides the divergence just below phi_mu.
  return p.phi_mu - (p.phi_0 - p.phi_mu) * std::expm1(-std::pow(p.s_star / s, p.beta));
}

double wyart_cates_eta_r(double phi, double s, const WyartCatesParameters& p) {
  // 1 - phi/phi_J with phi_J - phi = (phi_mu - phi) + (phi_0 - phi_mu)(1 - f): no
  // cancellation when phi_J and phi agree to many digits (just below phi_mu, s -> inf).
  const double x = std::pow(p.s_star / s, p.beta);
  const double phi_j = p.phi_mu - (p.phi_0 - p.phi_mu) * std::expm1(-x);
  const double gap = ((p.phi_mu - phi) - (p.phi_0 - p.phi_mu) * std::expm1(-x)) / phi_j;
  if (!(gap > 0)) return kInf;
  return p.amplitude / (gap * gap);
}

WyartCatesFit fit_wyart_cates(const WyartCatesData& data, WyartCatesLaw law) {
  const Selection sel = select_points(data);
  const bool unit = law == WyartCatesLaw::kUnitAmplitude;
  const std::size_t n_free = unit ? 4 : 5;
  if (sel.used.size() < n_free) return failed(law, sel, "too few usable points for the fit");
  if (distinct_phi(data, sel.used) < 2)
    return failed(law, sel, "fewer than 2 distinct phi: phi_0 and phi_mu not separable");

  Problem prob = make_problem(data, sel.used, law);
  const std::vector<double> base_sigma = prob.lsq.sigma;
  const double amplitude = unit ? 1.0 : amplitude_start(data, sel.used);
  std::vector<std::vector<double>> starts = starts_for(prob, amplitude);
  LeastSquaresSolution sol = best_of(prob.lsq, starts);
  const bool x_errors = std::any_of(prob.stress_sigma.begin(), prob.stress_sigma.end(),
                                    [](double s) { return s > 0; });
  for (int pass = 0; x_errors && sol.converged && pass < 3; ++pass) {
    apply_effective_variance(prob, base_sigma, sol.theta);
    sol = best_of(prob.lsq, {sol.theta});
  }
  if (!sol.converged) return failed(law, sel, sol.message);

  WyartCatesFit r;
  r.law = law;
  r.parameter_names = kNames;
  r.values = full_theta(prob, sol.theta);
  r.fixed.assign(kNames.size(), false);
  r.fixed[0] = unit;
  r.chi2 = sol.chi2;
  r.dof = static_cast<int>(sel.used.size()) - static_cast<int>(n_free);
  r.chi2_per_dof = r.dof > 0 ? r.chi2 / r.dof : kNaN;
  // As viscosity_fits: the PDG scale factor, errors never shrunk.
  const double scale2 = r.dof > 0 ? std::max(1.0, r.chi2_per_dof) : 1.0;
  r.error_scale = std::sqrt(scale2);
  const std::size_t off = unit ? 1 : 0;
  r.covariance.assign(kNames.size(), std::vector<double>(kNames.size(), 0.0));
  for (std::size_t a = 0; a < sol.covariance.size(); ++a)
    for (std::size_t b = 0; b < sol.covariance.size(); ++b)
      r.covariance[a + off][b + off] = sol.covariance[a][b] * scale2;
  for (std::size_t k = 0; k < kNames.size(); ++k)
    r.std_errors.push_back(std::sqrt(r.covariance[k][k]));
  r.used = sel.used;
  r.excluded = sel.excluded;
  r.converged = true;
  r.message = sol.message;

  // s* and beta are set by the crossover: without points on both sides of it, they are
  // an extrapolation, not a measurement.
  const double s_star = r.values[3];
  const bool below = std::any_of(prob.stress.begin(), prob.stress.end(),
                                 [s_star](double s) { return s < s_star; });
  const bool above = std::any_of(prob.stress.begin(), prob.stress.end(),
                                 [s_star](double s) { return s > s_star; });
  if (!below || !above)
    return failed(law, sel,
                  std::string("no point ") + (below ? "above" : "below") +
                      " the fitted onset s* = " + format_number(s_star) +
                      ": the crossover is not measured");
  if (!(r.std_errors[3] < s_star))
    return failed(law, sel,
                  "onset stress not determined: s* = " + format_number(s_star) + " +- " +
                      format_number(r.std_errors[3]));
  return r;
}

ThickeningSlope max_thickening_slope(double phi, const WyartCatesParameters& p) {
  if (p.phi_mu < p.phi_0 && phi > p.phi_mu) {
    if (!(phi < p.phi_0)) return {kInf, 0.0};  // jammed at every stress
    // Jamming stress: phi_J(s) = phi, i.e. f = (phi_0 - phi)/(phi_0 - phi_mu).
    const double f = (p.phi_0 - phi) / (p.phi_0 - p.phi_mu);
    return {kInf, p.s_star * std::pow(-std::log(f), -1.0 / p.beta)};
  }
  return max_over_stress(phi, p);
}

DstOnset predict_dst_onset(const WyartCatesParameters& p) { return onset_of(p); }

DstOnset predict_dst_onset(const WyartCatesFit& fit) {
  if (!fit.converged) {
    DstOnset r;
    r.message = "the Wyart-Cates fit did not converge";
    return r;
  }
  const std::vector<double> theta = fit.values;
  DstOnset r = onset_of(from_vector(theta));
  if (!r.found) return r;
  // Linearised: central differences of (phi_DST, s_DST) in each parameter, steps 1/100 of
  // its error (the law is smooth on that scale), against the full covariance.
  std::vector<double> g_phi(theta.size(), 0.0), g_s(theta.size(), 0.0);
  for (std::size_t k = 0; k < theta.size(); ++k) {
    const double h = 0.01 * fit.std_errors[k];
    if (!(h > 0) || !std::isfinite(h)) continue;
    std::vector<double> up = theta, down = theta;
    up[k] += h;
    down[k] -= h;
    const DstOnset a = onset_of(from_vector(up)), b = onset_of(from_vector(down));
    if (!a.found || !b.found) {
      r.phi_err = r.stress_err = kNaN;
      r.message += "; errors not propagated (onset lost within 0.01 sigma)";
      return r;
    }
    g_phi[k] = (a.phi - b.phi) / (2 * h);
    g_s[k] = (a.stress - b.stress) / (2 * h);
  }
  double v_phi = 0, v_s = 0;
  for (std::size_t a = 0; a < theta.size(); ++a)
    for (std::size_t b = 0; b < theta.size(); ++b) {
      v_phi += g_phi[a] * fit.covariance[a][b] * g_phi[b];
      v_s += g_s[a] * fit.covariance[a][b] * g_s[b];
    }
  r.phi_err = std::sqrt(std::max(v_phi, 0.0));
  r.stress_err = std::isfinite(r.stress) ? std::sqrt(std::max(v_s, 0.0)) : kNaN;
  return r;
}

}  // namespace rheo::analysis
