#pragma once
// Fits of the flow curve: Maron-Pierce and free-exponent divergence of eta_r(phi), and the
// Boyer, Guazzelli & Pouliquen (2011) laws phi(J), mu_m(J). Weighted by 1/sigma^2;
// parameter errors from the covariance scaled by max(1, chi2/dof) (docs/analysis.md).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rheo::analysis {

enum class FitModel {
  kMaronPierce,          // eta_r = A (1 - phi/phi_J)^-2            params A, phi_J
  kFreeExponent,         // eta_r = A (1 - phi/phi_J)^-beta         params A, phi_J, beta
  kBoyerVolumeFraction,  // J = (phi_m/phi - 1)^2, i.e. phi = phi_m / (1 + sqrt J)   phi_m
  kBoyerFriction,        // mu = mu1 + (mu2 - mu1)/(1 + J0/J) + J + 2.5 phi_m sqrt J
                         //   params mu1, mu2, J0; phi_m fixed from kBoyerVolumeFraction
                         //   (or kBoyerPhiOfJ)
  kBoyerPhiOfJ,          // phi = phi_m / (1 + sqrt J), J imposed (pressure control)  phi_m
};

// Stable names: "maron-pierce", "free", "boyer-phi", "boyer-mu", "boyer-phi-of-J".
std::string to_string(FitModel model);
std::optional<FitModel> parse_fit_model(std::string_view name);

// Points to fit. For eta_r fits x = phi, y = eta_r; for the Boyer volume-fraction fit
// x = phi, y = J (phi is the control variable, J the measured one); for the friction fit
// x = J, y = mu_m. sigma = standard error of y. `exclusion` is optional (empty or one entry
// per point): a non-empty entry leaves the point out with that reason (e.g. quality flags).
// x_sigma is optional and used by the friction fit only (J is measured too): it enters as
// an effective variance sigma^2 + (dmu/dJ sigma_J)^2, neglecting the mu-J correlation.
struct FitData {
  std::vector<double> x, y, sigma;
  std::vector<std::string> exclusion;
  std::vector<double> x_sigma;
};

struct ExcludedPoint {
  std::size_t index = 0;  // into FitData
  std::string reason;
};

struct FitResult {
  FitModel model = FitModel::kMaronPierce;
  std::vector<std::string> parameter_names;
  std::vector<double> values;
  std::vector<double> std_errors;
  std::vector<bool> fixed;  // taken from another fit (its error propagated), not adjusted
  std::vector<std::vector<double>> covariance;  // same order and scaling as std_errors
  double chi2 = 0;
  int dof = 0;                 // used points - free parameters
  double chi2_per_dof = 0;     // NaN when dof = 0
  double error_scale = 1;      // sqrt(max(1, chi2/dof)) applied to the errors
  bool converged = false;
  std::string message;
  std::vector<std::size_t> used;
  std::vector<ExcludedPoint> excluded;

  // By name; throw std::out_of_range for an unknown name.
  double value(std::string_view name) const;
  double error(std::string_view name) const;
};

FitResult fit_maron_pierce(const FitData& phi_eta_r);
FitResult fit_free_exponent(const FitData& phi_eta_r);

struct BoyerFit {
  FitResult volume_fraction;  // kBoyerVolumeFraction, on (phi, J)
  FitResult friction;         // kBoyerFriction, on (J, mu_m)
};
// Under imposed pressure (docs/analysis.md, "Controlled runs"): J is the control variable,
// phi the measured one, so phi(J) = phi_m / (1 + sqrt J) is fitted as it stands, x = J,
// y = phi, sigma = SE(phi). phi_m enters linearly: the weighted linear solution starts the
// minimiser, which then gives the covariance like every other fit.
FitResult fit_boyer_phi_of_j(const FitData& j_phi);
// fit_boyer_phi_of_j on (J, phi), then the friction law on (J, mu) with its phi_m fixed
// and propagated as in fit_boyer. BoyerFit::volume_fraction is the kBoyerPhiOfJ fit.
BoyerFit fit_boyer_imposed_pressure(const FitData& j_phi, const FitData& j_mu);

// phi_m from (phi, J) first, then mu1, mu2, J0 from (J, mu_m) with phi_m fixed; the error of
// phi_m is propagated into the friction parameters by refitting at phi_m +- sigma.
BoyerFit fit_boyer(const FitData& phi_j, const FitData& j_mu);

// The fitted curve y(x) in the FitData convention of its model (NaN if not converged):
// phi(J) for kBoyerPhiOfJ.
double evaluate_fit(const FitResult& fit, double x);

double maron_pierce(double phi, double a, double phi_j, double beta = 2.0);
double boyer_viscous_number(double phi, double phi_m);   // J(phi) = (phi_m/phi - 1)^2
double boyer_volume_fraction(double j, double phi_m);    // phi(J) = phi_m / (1 + sqrt J)
double boyer_friction(double j, double mu1, double mu2, double j0, double phi_m);

}  // namespace rheo::analysis
