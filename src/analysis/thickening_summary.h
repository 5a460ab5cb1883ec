#pragma once
// Per-phi summary of a shear-thickening flow curve, model-free: how much eta_r grows from
// the lowest to the highest stress, and whether the measured rate falls with the stress
// somewhere (an S-shaped flow curve, the signature of DST under imposed stress).
// docs/analysis.md, "Shear thickening: Wyart-Cates fit".
#include <cstddef>
#include <string>
#include <vector>

namespace rheo::analysis {

// One flow-curve point. stress = sigma/sigma* (measured); shear_rate = the measured
// gamma_dot in units of sigma*/eta_f; frictional_fraction = share of frictional contacts
// (NaN = not known).
struct ThickeningPoint {
  double phi = 0;
  double stress = 0;
  double eta_r = 0, eta_r_err = 0;
  double shear_rate = 0, shear_rate_err = 0;
  double frictional_fraction = 0;
};

struct ThickeningSummary {
  double phi = 0;                    // of the group's first point
  std::vector<std::size_t> points;   // into the input, by increasing stress
  std::size_t distinct_stresses = 0;
  double stress_low = 0, stress_high = 0;
  // The Newtonian plateaus as measured: eta_r at the lowest and at the highest stress.
  double eta_r_low = 0, eta_r_low_err = 0;
  double eta_r_high = 0, eta_r_high_err = 0;
  // eta_r_high / eta_r_low, error linearised from independent errors; NaN (and 0) with
  // fewer than two distinct stresses.
  double thickening_ratio = 0, thickening_ratio_err = 0;
  double frictional_fraction_low = 0, frictional_fraction_high = 0;
  // S-shaped: for some stresses s_i < s_j (strictly: not replicas) the rate at s_j is below
  // the rate at s_i by more than 2 combined standard errors, sqrt(err_i^2 + err_j^2). The
  // range is the most significant such pair (drop / error): the rate's peak and trough
  // (NaN if none).
  bool s_shaped = false;
  double s_shape_stress_low = 0, s_shape_stress_high = 0;
};

struct ThickeningSummaries {
  std::vector<ThickeningSummary> by_phi;  // increasing phi
  // Points with a non-finite phi or stress, left out of every group.
  std::vector<std::size_t> skipped;
};

// Groups by phi rounded to 1e-9 (exact equality of the rounded values), sorts each group
// by stress (ties keep input order).
ThickeningSummaries summarise_thickening(const std::vector<ThickeningPoint>& points);

}  // namespace rheo::analysis
