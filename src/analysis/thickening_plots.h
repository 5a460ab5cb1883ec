#pragma once
// Figures of a shear-thickening campaign (docs/analysis.md, "Shear thickening campaigns"),
// rendered with gnuplot like plots.h's: one colour and symbol per phi, log-log axes, error
// bars of 1 standard error, the fitted Wyart-Cates law when it converged (fit may be null).
// Each throws std::invalid_argument when there is nothing to draw, std::runtime_error when
// gnuplot fails.
#include <filesystem>
#include <vector>

#include "analysis/plots.h"
#include "analysis/thickening_report.h"

namespace rheo::analysis {

// eta_r against the measured s = sigma/sigma*, with the law's eta_r(s) at each phi.
void plot_thickening_viscosity(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                               const std::filesystem::path& output,
                               const PlotOptions& options = {});

// eta_r against the measured gdot eta_f/sigma*: the flow curve where an S shape shows, with
// the law's curve (s/eta_r(s), eta_r(s)) at each phi, which turns back at DST.
void plot_thickening_rate(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                          const std::filesystem::path& output, const PlotOptions& options = {});

// The phi-s state diagram: the points (filled where the law's local slope at the point is
// < 1, open squares where it is >= 1, crosses beyond the law's phi_J), the jamming line
// phi_J(s), the DST region's boundary (slope = 1) and phi_DST dashed.
void plot_thickening_state(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                           const DstOnset* onset, const std::filesystem::path& output,
                           const PlotOptions& options = {});

// The frictional share of contacts against s, lin-log, with the law's f(s) = exp(-(s*/s)^beta)
// dashed; std::invalid_argument when no row has one.
void plot_frictional_fraction(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                              const std::filesystem::path& output,
                              const PlotOptions& options = {});

}  // namespace rheo::analysis
