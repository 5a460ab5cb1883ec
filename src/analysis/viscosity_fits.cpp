#include "analysis/viscosity_fits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/least_squares.h"

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- point selection -------------------------------------------------------------------

struct Selection {
  std::vector<std::size_t> used;
  std::vector<ExcludedPoint> excluded;
};

// Leaves out points a fit cannot use, each with the reason. x must be > 0 (phi, or J in the
// friction fit); with positive_y, y too (eta_r and J).
Selection select_points(const FitData& d, bool positive_y) {
  Selection s;
  const std::size_t n = d.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double x = d.x[i];
    const double y = i < d.y.size() ? d.y[i] : kNaN;
    const double e = i < d.sigma.size() ? d.sigma[i] : kNaN;
    std::string reason;
    if (i < d.exclusion.size() && !d.exclusion[i].empty()) reason = "flagged: " + d.exclusion[i];
    else if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(e)) reason = "non-finite";
    else if (!(x > 0)) reason = "non-positive x";
    else if (positive_y && !(y > 0)) reason = "non-positive value";
    else if (!(e > 0)) reason = "non-positive error";
    if (reason.empty()) s.used.push_back(i);
    else s.excluded.push_back({i, reason});
  }
  return s;
}

LeastSquaresProblem problem_for(const FitData& d, const std::vector<std::size_t>& used) {
  LeastSquaresProblem p;
  for (std::size_t i : used) {
    p.x.push_back(d.x[i]);
    p.y.push_back(d.y[i]);
    p.sigma.push_back(d.sigma[i]);
  }
  return p;
}

double max_x(const FitData& d, const std::vector<std::size_t>& used) {
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t i : used) m = std::max(m, d.x[i]);
  return m;
}

// ---- result assembly ---------------------------------------------------------------------

FitResult failed(FitModel model, std::vector<std::string> names, const Selection& sel,
                 const std::string& message) {
  FitResult r;
  r.model = model;
  r.parameter_names = std::move(names);
  r.values.assign(r.parameter_names.size(), kNaN);
  r.std_errors.assign(r.parameter_names.size(), kNaN);
  r.fixed.assign(r.parameter_names.size(), false);
  r.chi2 = r.chi2_per_dof = kNaN;
  r.used = sel.used;
  r.excluded = sel.excluded;
  r.converged = false;
  r.message = message;
  return r;
}

FitResult assemble(FitModel model, const LeastSquaresProblem& prob,
                   const LeastSquaresSolution& sol, const Selection& sel) {
  std::vector<std::string> names;
  for (const ParameterSpec& p : prob.parameters) names.push_back(p.name);
  if (!sol.converged) return failed(model, names, sel, sol.message);
  FitResult r;
  r.model = model;
  r.parameter_names = names;
  r.values = sol.theta;
  r.fixed.assign(names.size(), false);
  r.chi2 = sol.chi2;
  r.dof = static_cast<int>(prob.x.size()) - static_cast<int>(names.size());
  r.chi2_per_dof = r.dof > 0 ? r.chi2 / r.dof : kNaN;
  // PDG-style scale factor: trust the stated errors unless the scatter says they are small.
  const double scale2 = r.dof > 0 ? std::max(1.0, r.chi2_per_dof) : 1.0;
  r.error_scale = std::sqrt(scale2);
  r.covariance = sol.covariance;
  for (auto& row : r.covariance)
    for (double& c : row) c *= scale2;
  for (std::size_t k = 0; k < names.size(); ++k)
    r.std_errors.push_back(std::sqrt(r.covariance[k][k]));
  r.used = sel.used;
  r.excluded = sel.excluded;
  r.converged = true;
  r.message = sol.message;
  return r;
}

// Runs every start and keeps the converged solution with the smallest chi2.
LeastSquaresSolution best_of(LeastSquaresProblem prob,
                             const std::vector<std::vector<double>>& starts) {
  LeastSquaresSolution best;
  best.message = "no starting point";
  for (const auto& start : starts) {
    for (std::size_t k = 0; k < start.size(); ++k) prob.parameters[k].initial = start[k];
    LeastSquaresSolution s = solve_least_squares(prob);
    if (s.converged && (!best.converged || s.chi2 < best.chi2)) best = std::move(s);
    else if (!best.converged && !s.converged) best = std::move(s);
  }
  return best;
}

// ---- eta_r(phi) divergence fits ----------------------------------------------------------

// The amplitude is linear given phi_J and beta: its weighted least-squares value.
double best_amplitude(const LeastSquaresProblem& p, double phi_j, double beta) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double f = maron_pierce(p.x[i], 1.0, phi_j, beta);
    const double w = 1.0 / (p.sigma[i] * p.sigma[i]);
    num += w * f * p.y[i];
    den += w * f * f;
  }
  return den > 0 && num > 0 ? num / den : 1.0;
}

// eta^(-1/2) = A^(-1/2) (1 - phi/phi_J) is linear in phi: its weighted fit gives phi_J.
std::optional<double> linearised_phi_j(const LeastSquaresProblem& p) {
  double sw = 0, sx = 0, sz = 0, sxx = 0, sxz = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double z = 1.0 / std::sqrt(p.y[i]);
    const double sz_i = 0.5 * p.sigma[i] / (p.y[i] * std::sqrt(p.y[i]));
    const double w = 1.0 / (sz_i * sz_i);
    sw += w;
    sx += w * p.x[i];
    sz += w * z;
    sxx += w * p.x[i] * p.x[i];
    sxz += w * p.x[i] * z;
  }
  const double det = sw * sxx - sx * sx;
  if (!(det > 0)) return std::nullopt;
  const double slope = (sw * sxz - sx * sz) / det;
  const double intercept = (sz - slope * sx) / sw;
  if (!(slope < 0) || !(intercept > 0)) return std::nullopt;
  return -intercept / slope;
}

LeastSquaresSolution solve_divergence(const FitData& d, const std::vector<std::size_t>& used,
                                      bool free_exponent, LeastSquaresProblem* prob_out) {
  LeastSquaresProblem prob = problem_for(d, used);
  const double phi_max = max_x(d, used);
  prob.parameters.push_back({"A", 1.0, Bound::kPositive, 0});
  prob.parameters.push_back({"phi_J", phi_max + 0.01, Bound::kAbove, phi_max});
  if (free_exponent) {
    prob.parameters.push_back({"beta", 2.0, Bound::kPositive, 0});
    prob.model = [](double phi, const std::vector<double>& t) {
      return maron_pierce(phi, t[0], t[1], t[2]);
    };
  } else {
    prob.model = [](double phi, const std::vector<double>& t) {
      return maron_pierce(phi, t[0], t[1]);
    };
  }

  std::vector<double> phi_j_starts = {phi_max + 0.005, phi_max + 0.02, phi_max + 0.06,
                                      phi_max + 0.15};
  if (auto lin = linearised_phi_j(prob); lin && *lin > phi_max) phi_j_starts.push_back(*lin);
  const std::vector<double> betas =
      free_exponent ? std::vector<double>{2.0, 1.5, 2.5, 3.0} : std::vector<double>{2.0};
  std::vector<std::vector<double>> starts;
  for (double beta : betas) {
    for (double pj : phi_j_starts) {
      std::vector<double> s = {best_amplitude(prob, pj, beta), pj};
      if (free_exponent) s.push_back(beta);
      starts.push_back(s);
    }
  }
  LeastSquaresSolution sol = best_of(prob, starts);
  if (prob_out) *prob_out = prob;
  return sol;
}

// ---- Boyer volume fraction --------------------------------------------------------------

LeastSquaresSolution solve_volume_fraction(const FitData& d, const std::vector<std::size_t>& used,
                                           LeastSquaresProblem* prob_out) {
  LeastSquaresProblem prob = problem_for(d, used);
  const double phi_max = max_x(d, used);
  prob.parameters.push_back({"phi_m", phi_max + 0.01, Bound::kAbove, phi_max});
  prob.model = [](double phi, const std::vector<double>& t) {
    return boyer_viscous_number(phi, t[0]);
  };
  // phi_m = phi (1 + sqrt J) point by point; its weighted mean is a good start.
  double sw = 0, s = 0;
  for (std::size_t i = 0; i < prob.x.size(); ++i) {
    const double w = 1.0 / (prob.sigma[i] * prob.sigma[i]);
    sw += w;
    s += w * prob.x[i] * (1.0 + std::sqrt(prob.y[i]));
  }
  std::vector<std::vector<double>> starts = {{phi_max + 0.005}, {phi_max + 0.03},
                                             {phi_max + 0.1}};
  if (sw > 0 && s / sw > phi_max) starts.push_back({s / sw});
  LeastSquaresSolution sol = best_of(prob, starts);
  if (prob_out) *prob_out = prob;
  return sol;
}

// Fits with a critical x (phi_J, phi_m) bounded above the largest used x. A top point that
// lies beyond the critical value estimated from the others (by more than 2 sigma) is not on
// the flowing branch: leave it out and try the next one.
template <class Solve>
FitResult fit_with_critical_x(FitModel model, const std::vector<std::string>& names,
                              std::size_t critical_index, const std::string& beyond_reason,
                              const FitData& d, Solve solve) {
  const std::size_t n_params = names.size();
  const bool positive_y = true;  // eta_r and J are positive
  Selection sel = select_points(d, positive_y);
  while (true) {
    if (sel.used.size() > n_params + 1) {
      const auto by_x = [&](std::size_t a, std::size_t b) { return d.x[a] < d.x[b]; };
      const auto top = std::max_element(sel.used.begin(), sel.used.end(), by_x);
      std::vector<std::size_t> rest;
      for (std::size_t i : sel.used)
        if (i != *top) rest.push_back(i);
      LeastSquaresProblem prob_rest;
      const LeastSquaresSolution others = solve(d, rest, &prob_rest);
      if (others.converged) {
        const double crit = others.theta[critical_index];
        const double crit_err = std::sqrt(others.covariance[critical_index][critical_index]);
        if (d.x[*top] > crit + 2.0 * crit_err) {
          sel.excluded.push_back({*top, beyond_reason});
          sel.used = rest;
          continue;
        }
      }
    }
    break;
  }
  std::sort(sel.excluded.begin(), sel.excluded.end(),
            [](const ExcludedPoint& a, const ExcludedPoint& b) { return a.index < b.index; });
  if (sel.used.size() < n_params)
    return failed(model, names, sel, "too few usable points for the fit");
  LeastSquaresProblem prob;
  const LeastSquaresSolution sol = solve(d, sel.used, &prob);
  return assemble(model, prob, sol, sel);
}

// ---- Boyer friction ----------------------------------------------------------------------

LeastSquaresProblem friction_problem(const FitData& d, const std::vector<std::size_t>& used,
                                     double phi_m) {
  LeastSquaresProblem prob = problem_for(d, used);
  prob.parameters = {{"mu1", 0.3, Bound::kNone, 0},
                     {"mu2", 0.7, Bound::kNone, 0},
                     {"J0", 0.005, Bound::kPositive, 0}};
  prob.model = [phi_m](double j, const std::vector<double>& t) {
    return boyer_friction(j, t[0], t[1], t[2], phi_m);
  };
  return prob;
}

// mu1 and mu2 enter linearly for a given J0: scan log J0 and solve the 2x2 system, keeping
// the best few as starting points of the full fit.
std::vector<std::vector<double>> friction_starts(const LeastSquaresProblem& p, double phi_m) {
  std::vector<std::pair<double, std::vector<double>>> scored;
  for (int k = 0; k <= 30; ++k) {
    const double j0 = std::pow(10.0, -6.0 + 0.2 * k);
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      const double j = p.x[i];
      const double s = 1.0 / (1.0 + j0 / j);       // weight of mu2
      const double f1 = 1.0 - s, f2 = s;           // mu = mu1 f1 + mu2 f2 + rest
      const double target = p.y[i] - j - 2.5 * phi_m * std::sqrt(j);
      const double w = 1.0 / (p.sigma[i] * p.sigma[i]);
      a11 += w * f1 * f1;
      a12 += w * f1 * f2;
      a22 += w * f2 * f2;
      b1 += w * f1 * target;
      b2 += w * f2 * target;
    }
    const double det = a11 * a22 - a12 * a12;
    if (!(std::abs(det) > 1e-300)) continue;
    const double mu1 = (a22 * b1 - a12 * b2) / det, mu2 = (a11 * b2 - a12 * b1) / det;
    double chi2 = 0;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      const double r = (boyer_friction(p.x[i], mu1, mu2, j0, phi_m) - p.y[i]) / p.sigma[i];
      chi2 += r * r;
    }
    scored.push_back({chi2, {mu1, mu2, j0}});
  }
  std::sort(scored.begin(), scored.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<double>> starts = {{0.32, 0.7, 0.005}};
  for (std::size_t k = 0; k < scored.size() && k < 3; ++k) starts.push_back(scored[k].second);
  return starts;
}

// Effective variance (Orear 1982): an error in J moves the point along the curve, adding
// (dmu/dJ sigma_J)^2 to its variance; re-evaluated a few times at the current parameters.
FitData with_effective_variance(const FitData& d, const std::vector<double>& theta,
                                double phi_m) {
  FitData e = d;
  for (std::size_t i = 0; i < d.x.size() && i < d.x_sigma.size(); ++i) {
    const double j = d.x[i], sj = d.x_sigma[i];
    if (!(j > 0) || !std::isfinite(sj) || !(sj > 0) || i >= e.sigma.size()) continue;
    const double h = 1e-4 * j;
    const double slope = (boyer_friction(j + h, theta[0], theta[1], theta[2], phi_m) -
                          boyer_friction(j - h, theta[0], theta[1], theta[2], phi_m)) / (2 * h);
    e.sigma[i] = std::sqrt(d.sigma[i] * d.sigma[i] + slope * slope * sj * sj);
  }
  return e;
}

FitResult fit_friction(const FitData& data, const FitResult& volume_fraction) {
  const std::vector<std::string> names = {"mu1", "mu2", "J0", "phi_m"};
  const Selection sel = select_points(data, /*positive_y=*/false);
  if (!volume_fraction.converged)
    return failed(FitModel::kBoyerFriction, names, sel, "phi_m fit did not converge");
  if (sel.used.size() < 3)
    return failed(FitModel::kBoyerFriction, names, sel, "too few usable points for the fit");
  const double phi_m = volume_fraction.values[0];
  const double phi_m_err = volume_fraction.std_errors[0];

  FitData d = data;
  const auto solve_at = [&](double pm, const std::vector<std::vector<double>>& starts) {
    return best_of(friction_problem(d, sel.used, pm), starts);
  };
  LeastSquaresProblem prob = friction_problem(d, sel.used, phi_m);
  LeastSquaresSolution sol = solve_at(phi_m, friction_starts(prob, phi_m));
  const bool x_errors = !data.x_sigma.empty();
  for (int pass = 0; x_errors && sol.converged && pass < 3; ++pass) {
    d = with_effective_variance(data, sol.theta, phi_m);
    prob = friction_problem(d, sel.used, phi_m);
    sol = solve_at(phi_m, {sol.theta});
  }
  FitResult r = assemble(FitModel::kBoyerFriction, prob, sol, sel);
  r.parameter_names = names;
  r.values.push_back(phi_m);
  r.std_errors.push_back(phi_m_err);
  r.fixed = {false, false, false, true};
  if (!r.converged) return r;

  // Propagate phi_m's error: d theta/d phi_m from refits at phi_m +- sigma.
  std::vector<double> shift(3, 0.0);
  if (phi_m_err > 0 && std::isfinite(phi_m_err)) {
    const LeastSquaresSolution up = solve_at(phi_m + phi_m_err, {sol.theta});
    const LeastSquaresSolution down = solve_at(phi_m - phi_m_err, {sol.theta});
    if (up.converged && down.converged)
      for (std::size_t k = 0; k < 3; ++k) shift[k] = 0.5 * (up.theta[k] - down.theta[k]);
    else
      r.message += "; phi_m error not propagated (refit failed)";
  }
  std::vector<std::vector<double>> cov(4, std::vector<double>(4, 0.0));
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < 3; ++b) cov[a][b] = r.covariance[a][b] + shift[a] * shift[b];
    cov[a][3] = cov[3][a] = shift[a] * phi_m_err;
  }
  cov[3][3] = phi_m_err * phi_m_err;
  r.covariance = cov;
  for (std::size_t k = 0; k < 3; ++k) r.std_errors[k] = std::sqrt(cov[k][k]);
  return r;
}

std::size_t index_of(const FitResult& r, std::string_view name) {
  for (std::size_t k = 0; k < r.parameter_names.size(); ++k)
    if (r.parameter_names[k] == name) return k;
  throw std::out_of_range("fit has no parameter " + std::string(name));
}

}  // namespace

std::string to_string(FitModel model) {
  switch (model) {
    case FitModel::kMaronPierce: return "maron-pierce";
    case FitModel::kFreeExponent: return "free";
    case FitModel::kBoyerVolumeFraction: return "boyer-phi";
    case FitModel::kBoyerFriction: return "boyer-mu";
    case FitModel::kBoyerPhiOfJ: return "boyer-phi-of-J";
  }
  return "unknown";
}

std::optional<FitModel> parse_fit_model(std::string_view name) {
  for (FitModel m : {FitModel::kMaronPierce, FitModel::kFreeExponent,
                     FitModel::kBoyerVolumeFraction, FitModel::kBoyerFriction,
                     FitModel::kBoyerPhiOfJ})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

double FitResult::value(std::string_view name) const { return values.at(index_of(*this, name)); }
double FitResult::error(std::string_view name) const {
  return std_errors.at(index_of(*this, name));
}

double maron_pierce(double phi, double a, double phi_j, double beta) {
  return a * std::pow(1.0 - phi / phi_j, -beta);
}
double boyer_viscous_number(double phi, double phi_m) {
  const double r = phi_m / phi - 1.0;
  return r * r;
}
double boyer_volume_fraction(double j, double phi_m) { return phi_m / (1.0 + std::sqrt(j)); }
double boyer_friction(double j, double mu1, double mu2, double j0, double phi_m) {
  return mu1 + (mu2 - mu1) / (1.0 + j0 / j) + j + 2.5 * phi_m * std::sqrt(j);
}

constexpr const char* kBeyondPhiJ = "phi beyond phi_J fitted to the other points";

FitResult fit_maron_pierce(const FitData& d) {
  const auto solve = [](const FitData& dd, const std::vector<std::size_t>& u,
                        LeastSquaresProblem* p) { return solve_divergence(dd, u, false, p); };
  return fit_with_critical_x(FitModel::kMaronPierce, {"A", "phi_J"}, 1, kBeyondPhiJ, d, solve);
}

FitResult fit_free_exponent(const FitData& d) {
  const auto solve = [](const FitData& dd, const std::vector<std::size_t>& u,
                        LeastSquaresProblem* p) { return solve_divergence(dd, u, true, p); };
  return fit_with_critical_x(FitModel::kFreeExponent, {"A", "phi_J", "beta"}, 1, kBeyondPhiJ, d,
                             solve);
}

BoyerFit fit_boyer(const FitData& phi_j, const FitData& j_mu) {
  BoyerFit b;
  b.volume_fraction = fit_with_critical_x(FitModel::kBoyerVolumeFraction, {"phi_m"}, 0,
                                          "phi beyond phi_m fitted to the other points", phi_j,
                                          solve_volume_fraction);
  b.friction = fit_friction(j_mu, b.volume_fraction);
  return b;
}

FitResult fit_boyer_phi_of_j(const FitData& d) {
  const std::vector<std::string> names = {"phi_m"};
  const Selection sel = select_points(d, /*positive_y=*/true);  // J > 0 and phi > 0
  if (sel.used.empty())
    return failed(FitModel::kBoyerPhiOfJ, names, sel, "too few usable points for the fit");
  LeastSquaresProblem prob = problem_for(d, sel.used);
  double num = 0, den = 0;  // phi_m is linear: its weighted least-squares value
  for (std::size_t i = 0; i < prob.x.size(); ++i) {
    const double f = boyer_volume_fraction(prob.x[i], 1.0);
    const double w = 1.0 / (prob.sigma[i] * prob.sigma[i]);
    num += w * f * prob.y[i];
    den += w * f * f;
  }
  prob.parameters.push_back({"phi_m", num / den, Bound::kPositive, 0});
  prob.model = [](double j, const std::vector<double>& t) {
    return boyer_volume_fraction(j, t[0]);
  };
  return assemble(FitModel::kBoyerPhiOfJ, prob, solve_least_squares(prob), sel);
}

BoyerFit fit_boyer_imposed_pressure(const FitData& j_phi, const FitData& j_mu) {
  BoyerFit b;
  b.volume_fraction = fit_boyer_phi_of_j(j_phi);
  b.friction = fit_friction(j_mu, b.volume_fraction);
  return b;
}

double evaluate_fit(const FitResult& f, double x) {
  if (!f.converged) return kNaN;
  const auto& v = f.values;
  switch (f.model) {
    case FitModel::kMaronPierce: return maron_pierce(x, v[0], v[1]);
    case FitModel::kFreeExponent: return maron_pierce(x, v[0], v[1], v[2]);
    case FitModel::kBoyerVolumeFraction: return boyer_viscous_number(x, v[0]);
    case FitModel::kBoyerFriction: return boyer_friction(x, v[0], v[1], v[2], v[3]);
    case FitModel::kBoyerPhiOfJ: return boyer_volume_fraction(x, v[0]);
  }
  return kNaN;
}

}  // namespace rheo::analysis
