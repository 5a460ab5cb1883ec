#pragma once
// Paper-style figures of a campaign, rendered with gnuplot (PNG via pngcairo, SVG, PDF).
// Each function throws std::runtime_error when gnuplot fails, std::invalid_argument for an
// unsupported extension or unusable data.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/flow_curve_table.h"
#include "analysis/steady_state.h"
#include "analysis/viscosity_fits.h"

namespace rheo::analysis {

struct PlotOptions {
  std::string title;                  // optional, printed verbatim above the axes
  std::filesystem::path sources_dir;  // non-empty: keep the gnuplot script and data here
  // plot_friction_law: mu_yy against J_yy (built on P_yy) instead of mu_m against J.
  bool normal_stress_yy = false;
};

// eta_r vs phi, log y, error bars; with a fit (kMaronPierce or kFreeExponent, fitted on
// viscosity_fit_data(rows)): the curve, phi_J as a dashed line with its value in the key,
// and the rows the fit left out as open symbols.
void plot_viscosity_curve(const std::vector<FlowCurveRow>& rows, const FitResult* fit,
                          const std::filesystem::path& output, const PlotOptions& options = {});

// mu_m vs J, log x, error bars in both; with a Boyer fit, the mu_m(J) curve and parameters.
void plot_friction_law(const std::vector<FlowCurveRow>& rows, const BoyerFit* fit,
                       const std::filesystem::path& output, const PlotOptions& options = {});

// Pressure control: phi against the imposed J (row.target), log x, error bars in phi; with
// a kBoyerPhiOfJ fit, its curve phi_m / (1 + sqrt J) and phi_m (docs/analysis.md,
// "Controlled runs").
void plot_volume_fraction_law(const std::vector<FlowCurveRow>& rows, const FitResult* fit,
                              const std::filesystem::path& output,
                              const PlotOptions& options = {});

// Stress control: eta_r against the measured stress stiffness number Sk_sigma (kStress) or
// stiffness number Sk (kShearRate), stiffness_numbers.h; log-log, error bars on both axes,
// one colour and symbol per phi.
enum class StressCurveAxis { kStress, kShearRate };
void plot_stress_flow_curve(const std::vector<FlowCurveRow>& rows, StressCurveAxis axis,
                            const std::filesystem::path& output, const PlotOptions& options = {});

// eta_r against strain for one run (the seed's Fig. 1(e)): the raw series in grey, the
// steady-state mean +- standard error as a band after the cut, the cut as a dashed line.
void plot_strain_series(const std::vector<double>& strain, const std::vector<double>& eta_r,
                        const SteadyStateEstimate& steady_state,
                        const std::filesystem::path& output, const PlotOptions& options = {});

}  // namespace rheo::analysis
