#pragma once
// Shear reversal (Gadala-Maria & Acrivos 1980): eta_r(gamma) after the shear direction is
// reversed at strain gamma_1, for one or several replicas. The replica mean curve with
// pointwise errors, its minimum, the strain to recover a fraction of the steady value, and
// the plateau after recovery against the steady value before the reversal
// (docs/analysis.md, "Shear reversal"). Pure functions.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/autocorrelated_mean.h"

namespace rheo::analysis {

struct ReversalInput {
  std::vector<double> strain;              // strain since the reversal, strictly increasing
  std::vector<std::vector<double>> eta_r;  // per replica, on that strain; sign-corrected so
                                           // that the steady value is positive
  MeanWithError steady;                    // steady eta_r before the reversal (mean > 0)
};

struct ReversalOptions {
  double recovery_fraction = 0.9;    // f: recovered when eta_r >= f * steady mean
  double smoothing_strain = 0;       // width w of the centred running mean used for the
                                     // minimum and the recovery (0: the raw samples)
  double plateau_start_strain = -1;  // plateau from this strain; < 0: half the last strain
  std::size_t min_samples = 10;      // fewer samples per replica: error
  double window_factor = 5.0;        // Sokal's c for the plateau's autocorrelated error
};

struct ReplicaReversal {
  double minimum = 0;          // of the smoothed curve, before the plateau start
  double minimum_strain = 0;
  bool recovered = false;      // the smoothed curve reaches f * steady after its minimum
  double recovery_strain = 0;  // first such strain (linear interpolation); 0 when the curve
                               // never falls below; meaningless when not recovered
  AutocorrelatedMean plateau;  // raw samples at strain >= plateau start
  double plateau_sample_std = 0;           // sample standard deviation of those (n - 1)
  double smoothed_plateau_sample_std = 0;  // the same of the smoothed curve
};

struct ReversalResponse {
  std::string error;  // non-empty: the input cannot be analysed (why); nothing else is set
  bool ok() const { return error.empty(); }

  std::size_t n_replicas = 0;
  bool single_replica = false;  // errors from one replica's own scatter (docs/analysis.md)
  std::vector<double> strain;     // the input strain
  std::vector<double> mean;       // replica mean of the raw eta_r at each strain
  std::vector<double> std_error;  // its standard error over replicas (single: plateau std)

  MeanWithError minimum;         // mean over replicas of each one's minimum, error over them
  MeanWithError minimum_strain;  // the same for the strain of the minimum
  double recovery_threshold = 0; // f * steady mean
  MeanWithError recovery_strain; // over the replicas that recovered
  std::size_t n_recovered = 0;
  bool not_recovered = false;    // some replica never reached the threshold

  double plateau_start = 0;      // strain the plateau starts at
  MeanWithError plateau;         // mean of replica plateau means; error as combine_replicas
  double plateau_difference = 0;         // plateau - steady
  double plateau_difference_error = 0;   // sqrt(se_plateau^2 + se_steady^2)
  double plateau_difference_sigmas = 0;  // difference / its error (0 when both are 0)
  bool plateau_before_recovery = false;  // a replica recovers after the plateau start

  std::vector<ReplicaReversal> replicas;
};

// Never throws for bad data: error says why (sizes, non-finite values, non-increasing
// strain, a non-positive steady value, f outside (0, 1), too few samples).
ReversalResponse analyse_reversal(const ReversalInput& input, const ReversalOptions& options = {});

// Centred running mean: the mean of y_j over |x_j - x_i| <= width / 2 (x increasing).
std::vector<double> running_mean(const std::vector<double>& x, const std::vector<double>& y,
                                 double width);

}  // namespace rheo::analysis
