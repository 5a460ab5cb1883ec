#pragma once
// Steady-state rheology of one run (and of an ensemble of replicas) from the LAMMPS
// pressure tensor. Signs: LAMMPS reports P = -sigma (particle stress), see docs/analysis.md.
#include <cstddef>
#include <vector>

#include "analysis/autocorrelated_mean.h"
#include "analysis/run_control.h"
#include "analysis/steady_state.h"
#include "analysis/stress_series.h"

namespace rheo::analysis {

struct RheologyQuantities {
  MeanWithError eta_r;     // sigma_xy / (eta_f gdot) = -P_xy / (eta_f gdot); no solvent 1
  MeanWithError pressure;  // particle pressure (P_xx + P_yy + P_zz) / 3, in LAMMPS units
  MeanWithError eta_n;     // pressure / (eta_f gdot) = 1 / J
  MeanWithError n1;        // (sigma_xx - sigma_yy) / (eta_f gdot) = -(P_xx - P_yy) / (eta_f gdot)
  MeanWithError n2;        // (sigma_yy - sigma_zz) / (eta_f gdot) = -(P_yy - P_zz) / (eta_f gdot)
  MeanWithError mu_m;      // <sigma_xy> / <P>, ratio of means
  MeanWithError viscous_number;  // J = eta_f gdot / <P>
  // Filled in every mode (docs/analysis.md, "Controlled runs"); NaN in records from before.
  MeanWithError shear_rate;         // <gdot>: measured under stress control, else the
                                    //   imposed rate with zero error
  MeanWithError volume_fraction;    // <phi>: measured under pressure control, else the
                                    //   fixed phi with zero error (NaN when not given)
  MeanWithError shear_stress;       // <sigma_xy> = -<P_xy>, LAMMPS units
  MeanWithError pressure_yy;        // <P_yy>, the controlled normal stress, LAMMPS units
  MeanWithError mu_yy;              // <sigma_xy> / <P_yy>, ratio of means
  MeanWithError viscous_number_yy;  // J_yy = eta_f <gdot> / <P_yy>, ratio of means
};

// Every quantity of RheologyQuantities, for code that treats them alike.
inline constexpr MeanWithError RheologyQuantities::*kRheologyQuantityMembers[] = {
    &RheologyQuantities::eta_r,           &RheologyQuantities::pressure,
    &RheologyQuantities::eta_n,           &RheologyQuantities::n1,
    &RheologyQuantities::n2,              &RheologyQuantities::mu_m,
    &RheologyQuantities::viscous_number,  &RheologyQuantities::shear_rate,
    &RheologyQuantities::volume_fraction, &RheologyQuantities::shear_stress,
    &RheologyQuantities::pressure_yy,     &RheologyQuantities::mu_yy,
    &RheologyQuantities::viscous_number_yy,
};

struct RunRheology {
  double shear_rate = 0;  // control.shear_rate
  double eta_f = 0;
  RunControl control;     // mode rate unless analysed as a controlled run
  // Of eta_r(strain); its cut applies to every quantity. In a controlled run the cut is the
  // later of eta_r's and the controlled output's, its doubts are both series' (the output's
  // reasons prefixed "shear rate: " or "volume fraction: "), its mean and error eta_r's.
  SteadyStateEstimate steady_state;
  // Stress: the measured shear rate's, pressure: the volume fraction's, at the same cut.
  // Rate: not estimated (default).
  SteadyStateEstimate output_steady_state;
  RheologyQuantities quantities;
};

// Per-sample strain: the sample's accumulated strain when it has one, else shear_rate *
// time (sample_strain, stress_series.h). Throws std::invalid_argument when shear_rate or
// eta_f is not positive.
std::vector<double> sample_strains(const StressSeries& series, double shear_rate);
std::vector<double> reduced_viscosity_series(const StressSeries& series, double shear_rate,
                                             double eta_f);

// The seed's run: imposed rate at fixed volume. The same as analyse_run(series,
// RunControl{ControlMode::rate, shear_rate}, eta_f, options).
RunRheology analyse_run(const StressSeries& series, double shear_rate, double eta_f,
                        const SteadyStateOptions& options = {});

// A run under any control mode (docs/analysis.md, "Controlled runs"). rate: as above.
// stress: the cut is the later of the measured rate's gdot(strain) and eta_r's, with
// eta_r_i = sigma_xy,i / (eta_f gdot_i) for the cut only; eta_r, eta_n, N1, N2, J, J_yy
// are ratios of means over <gdot>, errors by linearisation. pressure: the rate is imposed
// (quantities as in rate mode), the cut the later of phi(strain)'s and eta_r's. Throws
// std::invalid_argument when control.shear_rate or eta_f is not positive and finite.
RunRheology analyse_run(const StressSeries& series, const RunControl& control, double eta_f,
                        const SteadyStateOptions& options = {});

struct EnsembleRheology {
  std::size_t n_replicas = 0;
  RheologyQuantities quantities;  // mean of replica means; errors as documented below
  bool any_no_plateau = false;
};

// Mean of the replica means. Error for n >= 2: the larger of the between-replica standard
// error std(means)/sqrt(n) and the pooled within-run error sqrt(sum se^2)/n (the former
// sees configuration-to-configuration scatter, the latter guards against the large
// sampling noise of a 2- or 3-replica standard deviation). For n = 1: that run's error.
EnsembleRheology combine_replicas(const std::vector<RunRheology>& runs);

}  // namespace rheo::analysis
