#pragma once
// Wyart & Cates (2014) shear thickening: the jamming fraction moves with the stress,
// phi_J(s) = f phi_mu + (1 - f) phi_0, f(s) = exp(-(s*/s)^beta), s = sigma/sigma* (the
// campaign's nominal onset scale), and eta_r(phi, s) = A (1 - phi/phi_J(s))^-2, the
// Maron-Pierce law of viscosity_fits.h. One weighted fit of all (phi, s, eta_r) points;
// the predicted onset of discontinuous thickening from the fitted law (docs/analysis.md,
// "Shear thickening: Wyart-Cates fit").
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/viscosity_fits.h"

namespace rheo::analysis {

enum class WyartCatesLaw {
  kMaronPierce,    // eta_r = A (1 - phi/phi_J(s))^-2, A fitted (the tool's main eta_r(phi) law)
  kUnitAmplitude,  // eta_r = (1 - phi/phi_J(s))^-2, A = 1 (Wyart & Cates 2014, Mari et al. 2014)
};

// Stable names: "maron-pierce", "unit-amplitude".
std::string to_string(WyartCatesLaw law);
std::optional<WyartCatesLaw> parse_wyart_cates_law(std::string_view name);

// One entry per point, index-aligned. stress = the MEASURED sigma/sigma* of the point;
// stress_sigma is optional (empty or one per point): its standard error, entered as an
// effective variance. exclusion as in FitData (non-empty = left out with that reason).
struct WyartCatesData {
  std::vector<double> phi, stress, stress_sigma, eta_r, eta_r_sigma;
  std::vector<std::string> exclusion;
};

struct WyartCatesParameters {
  double amplitude = 1;  // A
  double phi_0 = 0;      // frictionless jamming fraction (s -> 0)
  double phi_mu = 0;     // frictional jamming fraction (s -> infinity)
  double s_star = 1;     // onset stress over the nominal sigma*
  double beta = 1;
};

// Parameter order of WyartCatesFit: A, phi_0, phi_mu, s_star, beta.
inline constexpr std::size_t kWyartCatesParameterCount = 5;

struct WyartCatesFit {
  WyartCatesLaw law = WyartCatesLaw::kMaronPierce;
  std::vector<std::string> parameter_names;  // "A", "phi_0", "phi_mu", "s_star", "beta"
  std::vector<double> values;
  std::vector<double> std_errors;
  std::vector<bool> fixed;  // A under kUnitAmplitude: 1, error 0, not adjusted
  std::vector<std::vector<double>> covariance;  // 5 x 5, scaled like std_errors
  double chi2 = 0;
  int dof = 0;              // used points - free parameters
  double chi2_per_dof = 0;  // NaN when dof = 0
  double error_scale = 1;   // sqrt(max(1, chi2/dof)) applied to the errors
  bool converged = false;
  std::string message;
  std::vector<std::size_t> used;       // into WyartCatesData
  std::vector<ExcludedPoint> excluded;

  // By name; throw std::out_of_range for an unknown name.
  double value(std::string_view name) const;
  double error(std::string_view name) const;
  WyartCatesParameters parameters() const;  // NaN fields if not converged
};

// Refuses (converged = false, message) with fewer usable points than free parameters,
// fewer than 2 distinct phi, no used point below or none above the fitted s*, an s*
// whose error exceeds it (the crossover not measured), or a minimiser that does not
// converge (including a singular normal matrix).
WyartCatesFit fit_wyart_cates(const WyartCatesData& data,
                              WyartCatesLaw law = WyartCatesLaw::kMaronPierce);

double wyart_cates_fraction_frictional(double s, const WyartCatesParameters& p);  // f(s)
double wyart_cates_phi_j(double s, const WyartCatesParameters& p);
// +infinity at and beyond phi_J(s) (shear jammed).
double wyart_cates_eta_r(double phi, double s, const WyartCatesParameters& p);

// The steepest thickening at fixed phi: max over s of d ln eta_r / d ln s. Flow curve
// gamma_dot = s / eta_r (units sigma*/eta_f) is monotonic iff slope < 1 (CST), S-shaped
// from slope >= 1 (DST). For phi > phi_mu the viscosity diverges at a finite stress:
// slope = +infinity and stress = that jamming stress; with phi_mu >= phi_0 (no
// thickening) the slope is 0 at stress NaN.
struct ThickeningSlope {
  double slope = 0;
  double stress = 0;  // s at the maximum
};
ThickeningSlope max_thickening_slope(double phi, const WyartCatesParameters& p);

// The smallest phi whose flow curve is S-shaped (max slope = 1), by bisection over
// (0, phi_mu]; the slope is independent of A, so phi_DST depends on phi_0, phi_mu, beta
// and its stress on s* too. Errors linearised: numerical gradient in the parameters
// against the fit's covariance.
struct DstOnset {
  bool found = false;
  double phi = 0, phi_err = 0;
  double stress = 0, stress_err = 0;  // s at the onset (where the slope reaches 1)
  std::string message;
};
DstOnset predict_dst_onset(const WyartCatesParameters& p);  // errors 0
DstOnset predict_dst_onset(const WyartCatesFit& fit);

}  // namespace rheo::analysis
