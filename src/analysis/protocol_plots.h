#pragma once
// Figures of protocol runs (docs/analysis.md, "Protocol figures"), rendered with gnuplot
// like plots.h: G' and G'' of oscillatory sweeps, eta_r after a reversal, and the
// Lissajous-Bowditch figures of one cycle. Each throws std::invalid_argument when there is
// nothing to draw (or an unsupported extension), std::runtime_error when gnuplot fails.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/plots.h"
#include "analysis/protocol_report.h"

namespace rheo::analysis {

// G'/(eta_f omega) (filled circles) and G''/(eta_f omega) (open squares) with error bars
// against gamma_0 (amplitude sweeps) or omega (frequency sweeps), log-log, one colour per
// sweep; values <= 0 cannot be drawn on the log axis and are left out (said in the key).
void plot_moduli_sweeps(const std::vector<ModuliSweep>& sweeps,
                        const std::filesystem::path& output, const PlotOptions& options = {});

// One curve of eta_r against a strain: the mean with a +- s.e. band, and a reference
// value (the forward steady eta_r) as a dashed line when finite.
struct StrainCurve {
  std::string label;
  std::vector<double> strain, mean, std_error;  // std_error may be empty
  double reference = NAN;
};
void plot_strain_curves(const std::vector<StrainCurve>& curves, const std::string& xlabel,
                        const std::filesystem::path& output, const PlotOptions& options = {});

// One oscillation cycle in two panels of one figure: sigma_xy / (eta_f gamma_0 omega)
// against gamma / gamma_0 (elastic Lissajous) and against gdot / (gamma_0 omega) (viscous
// Lissajous), the first-harmonic ellipse of G', G'' (stress units) dashed.
struct LissajousCycle {
  std::vector<double> strain, shear_rate, shear_stress;  // the cycle's samples
  double strain_amplitude = 0, angular_frequency = 0, eta_f = 0;
  double storage_modulus = 0, loss_modulus = 0;  // G', G'' of the cycle, stress units
  long long index = 0;
};
void plot_lissajous(const LissajousCycle& cycle, const std::filesystem::path& output,
                    const PlotOptions& options = {});

}  // namespace rheo::analysis
