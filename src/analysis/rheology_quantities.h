#pragma once
// Steady-state rheology of one run (and of an ensemble of replicas) from the LAMMPS
// pressure tensor. Signs: LAMMPS reports P = -sigma (particle stress), see docs/analysis.md.
#include <cstddef>
#include <vector>

#include "analysis/autocorrelated_mean.h"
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
};

struct RunRheology {
  double shear_rate = 0;
  double eta_f = 0;
  SteadyStateEstimate steady_state;  // of eta_r(strain); its cut applies to every quantity
  RheologyQuantities quantities;
};

// Per-sample strain = shear_rate * time. Throws std::invalid_argument when shear_rate or
// eta_f is not positive.
std::vector<double> sample_strains(const StressSeries& series, double shear_rate);
std::vector<double> reduced_viscosity_series(const StressSeries& series, double shear_rate,
                                             double eta_f);

RunRheology analyse_run(const StressSeries& series, double shear_rate, double eta_f,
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
