#pragma once
// The phi-stress state diagram of a fitted Wyart-Cates law (wyart_cates_fit.h): the local
// thickening slope d ln eta_r / d ln s at any (phi, s), and at a given phi the stress range
// where it is >= 1 (where the flow curve gamma_dot = s/eta_r turns back: DST), bounded
// above by the jamming stress when phi > phi_mu. docs/analysis.md, "Shear thickening
// campaigns".
#include "analysis/wyart_cates_fit.h"

namespace rheo::analysis {

// Exact: 2 (phi/phi_J^2)(phi_0 - phi_mu) beta x e^-x / (1 - phi/phi_J), x = (s*/s)^beta;
// +infinity at and beyond phi_J(s) (shear jammed); NaN for s <= 0 or a non-finite input.
double local_thickening_slope(double phi, double s, const WyartCatesParameters& p);

// The stresses at one phi where the slope is >= 1: [low, high]. dst = false when it never
// is (phi below phi_DST, or no thickening). high is the jamming stress where phi_J(s) =
// phi when phi > phi_mu (beyond it the suspension is shear jammed, no steady flow), the
// upper crossing of 1 below phi_mu, and +infinity when the slope stays >= 1 as s grows.
// Crossings by bisection (to 1e-10 in ln s) on either side of max_thickening_slope's
// maximum, within its range ln x in [-36, 6].
struct DstStressRange {
  bool dst = false;
  double low = 0, high = 0;
};
DstStressRange dst_stress_range(double phi, const WyartCatesParameters& p);

}  // namespace rheo::analysis
