#include "analysis/reversal_response.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rheo::analysis {

namespace {

ReversalResponse failure(std::string message) {
  ReversalResponse r;
  r.error = std::move(message);
  return r;
}

std::string check_input(const ReversalInput& in, const ReversalOptions& o) {
  if (!(o.recovery_fraction > 0 && o.recovery_fraction < 1))
    return fmt::format("recovery fraction must lie in (0, 1) (f = {})", o.recovery_fraction);
  if (!std::isfinite(o.smoothing_strain) || o.smoothing_strain < 0)
    return "smoothing strain must be finite and non-negative";
  if (!std::isfinite(o.plateau_start_strain)) return "plateau start strain is not finite";
  if (!std::isfinite(in.steady.mean) || !(in.steady.mean > 0))
    return fmt::format("steady eta_r before the reversal must be finite and positive ({})",
                       in.steady.mean);
  if (!std::isfinite(in.steady.std_error) || in.steady.std_error < 0)
    return "steady eta_r error must be finite and non-negative";
  if (in.eta_r.empty()) return "no replica";
  const std::size_t n = in.strain.size();
  const std::size_t min_samples = std::max<std::size_t>(o.min_samples, 4);
  if (n < min_samples) return fmt::format("{} samples, at least {} needed", n, min_samples);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(in.strain[i])) return fmt::format("strain of sample {} is not finite", i);
    if (i > 0 && !(in.strain[i] > in.strain[i - 1]))
      return fmt::format("strain not strictly increasing at sample {}", i);
  }
  for (std::size_t r = 0; r < in.eta_r.size(); ++r) {
    if (in.eta_r[r].size() != n)
      return fmt::format("replica {} has {} values for {} strains", r, in.eta_r[r].size(), n);
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(in.eta_r[r][i]))
        return fmt::format("eta_r of replica {} at sample {} is not finite", r, i);
  }
  return {};
}

double sample_std(const std::vector<double>& y, std::size_t from) {
  const std::size_t n = y.size() - from;
  if (n < 2) return 0;
  double m = 0, ss = 0;
  for (std::size_t i = from; i < y.size(); ++i) m += y[i];
  m /= static_cast<double>(n);
  for (std::size_t i = from; i < y.size(); ++i) ss += (y[i] - m) * (y[i] - m);
  return std::sqrt(ss / static_cast<double>(n - 1));
}

// Mean over replicas and the standard error of that mean, std / sqrt(n) (n - 1 in std).
MeanWithError over_replicas(const std::vector<double>& v) {
  MeanWithError m;
  for (double x : v) m.mean += x / static_cast<double>(v.size());
  m.std_error = sample_std(v, 0) / std::sqrt(static_cast<double>(v.size()));
  return m;
}

// Half the strain span of the samples in [from, to) where pred holds: how far along the
// strain a single, noisy curve is indistinguishable (within one noise std) from a point.
template <typename Pred>
double half_span(const std::vector<double>& x, std::size_t from, std::size_t to, Pred pred) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = from; i < to; ++i)
    if (pred(i)) {
      lo = std::min(lo, x[i]);
      hi = std::max(hi, x[i]);
    }
  return hi >= lo ? (hi - lo) / 2 : 0;
}

struct ReplicaDetail {
  ReplicaReversal result;
  std::size_t minimum_index = 0;
  double minimum_strain_spread = 0, recovery_strain_spread = 0;  // single-replica errors
};

ReplicaDetail analyse_replica(const std::vector<double>& x, const std::vector<double>& y,
                              std::size_t plateau_index, double threshold,
                              const ReversalOptions& o) {
  ReplicaDetail d;
  ReplicaReversal& r = d.result;
  const std::vector<double> s = running_mean(x, y, o.smoothing_strain);
  const auto first = s.begin();
  const auto min_it = std::min_element(first, first + static_cast<long>(plateau_index));
  d.minimum_index = static_cast<std::size_t>(min_it - first);
  r.minimum = *min_it;
  r.minimum_strain = x[d.minimum_index];

  if (r.minimum >= threshold) {  // never fell below: recovered from the start
    r.recovered = true;
    r.recovery_strain = x.front();
  } else {
    for (std::size_t i = d.minimum_index + 1; i < s.size(); ++i)
      if (s[i] >= threshold) {
        r.recovered = true;
        const double w = (threshold - s[i - 1]) / (s[i] - s[i - 1]);
        r.recovery_strain = x[i - 1] + w * (x[i] - x[i - 1]);
        break;
      }
  }

  r.plateau = autocorrelated_mean(y.data() + plateau_index, y.size() - plateau_index,
                                  o.window_factor);
  r.plateau_sample_std = sample_std(y, plateau_index);
  r.smoothed_plateau_sample_std = sample_std(s, plateau_index);
  const double noise = r.smoothed_plateau_sample_std;
  d.minimum_strain_spread = half_span(x, 0, plateau_index,
                                      [&](std::size_t i) { return s[i] <= r.minimum + noise; });
  d.recovery_strain_spread = half_span(x, d.minimum_index, s.size(), [&](std::size_t i) {
    return std::abs(s[i] - threshold) <= noise;
  });
  return d;
}

}  // namespace

std::vector<double> running_mean(const std::vector<double>& x, const std::vector<double>& y,
                                 double width) {
  if (!(width > 0)) return y;
  std::vector<double> out(y.size());
  std::vector<double> prefix(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) prefix[i + 1] = prefix[i] + y[i];
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  for (std::size_t i = 0; i < y.size(); ++i) {
    while (x[i] - x[lo] > width / 2) ++lo;
    while (hi < y.size() && x[hi] - x[i] <= width / 2) ++hi;
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

ReversalResponse analyse_reversal(const ReversalInput& in, const ReversalOptions& o) {
  if (std::string e = check_input(in, o); !e.empty()) return failure(e);
  ReversalResponse r;
  const std::vector<double>& x = in.strain;
  const std::size_t n = x.size(), n_rep = in.eta_r.size();
  r.n_replicas = n_rep;
  r.single_replica = n_rep == 1;
  r.strain = x;
  r.plateau_start = o.plateau_start_strain >= 0 ? o.plateau_start_strain : x.back() / 2;
  const auto plateau_index = static_cast<std::size_t>(
      std::lower_bound(x.begin(), x.end(), r.plateau_start) - x.begin());
  if (plateau_index < 1 || n - plateau_index < 4)
    return failure(fmt::format(
        "plateau from strain {:.4g}: {} samples before it and {} in it (at least 1 and 4)",
        r.plateau_start, plateau_index, n - plateau_index));
  r.recovery_threshold = o.recovery_fraction * in.steady.mean;

  std::vector<ReplicaDetail> details;
  for (const std::vector<double>& y : in.eta_r)
    details.push_back(analyse_replica(x, y, plateau_index, r.recovery_threshold, o));
  for (const ReplicaDetail& d : details) r.replicas.push_back(d.result);

  // The mean curve with pointwise errors over replicas; one replica: its plateau's sample
  // std, the scatter a single realisation shows about the steady value.
  r.mean.assign(n, 0.0);
  r.std_error.assign(n, 0.0);
  std::vector<double> column(n_rep);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < n_rep; ++k) column[k] = in.eta_r[k][i];
    const MeanWithError m = over_replicas(column);
    r.mean[i] = m.mean;
    r.std_error[i] = r.single_replica ? details[0].result.plateau_sample_std : m.std_error;
  }

  std::vector<double> minima, minimum_strains, recoveries;
  for (const ReplicaDetail& d : details) {
    minima.push_back(d.result.minimum);
    minimum_strains.push_back(d.result.minimum_strain);
    if (d.result.recovered) {
      recoveries.push_back(d.result.recovery_strain);
      if (d.result.recovery_strain > r.plateau_start) r.plateau_before_recovery = true;
    }
  }
  r.n_recovered = recoveries.size();
  r.not_recovered = r.n_recovered < n_rep;
  if (r.single_replica) {
    const ReplicaDetail& d = details[0];
    r.minimum = {d.result.minimum, d.result.smoothed_plateau_sample_std};
    r.minimum_strain = {d.result.minimum_strain, d.minimum_strain_spread};
  } else {
    r.minimum = over_replicas(minima);
    r.minimum_strain = over_replicas(minimum_strains);
  }
  if (r.n_recovered == 1) {
    for (const ReplicaDetail& d : details)
      if (d.result.recovered) r.recovery_strain = {d.result.recovery_strain,
                                                   d.recovery_strain_spread};
  } else if (r.n_recovered > 1) {
    r.recovery_strain = over_replicas(recoveries);
  } else {
    r.recovery_strain = {0, 0};
  }

  // Plateau: mean of replica means; error as combine_replicas, the larger of the spread
  // over replicas and the pooled autocorrelated errors (one replica: its own error).
  std::vector<double> plateaus;
  double pooled = 0;
  for (const ReplicaDetail& d : details) {
    plateaus.push_back(d.result.plateau.mean);
    pooled += d.result.plateau.std_error * d.result.plateau.std_error;
  }
  const MeanWithError spread = over_replicas(plateaus);
  r.plateau.mean = spread.mean;
  r.plateau.std_error = std::sqrt(pooled) / static_cast<double>(n_rep);
  if (!r.single_replica) r.plateau.std_error = std::max(r.plateau.std_error, spread.std_error);

  r.plateau_difference = r.plateau.mean - in.steady.mean;
  r.plateau_difference_error = std::hypot(r.plateau.std_error, in.steady.std_error);
  if (r.plateau_difference_error > 0)
    r.plateau_difference_sigmas = r.plateau_difference / r.plateau_difference_error;
  else if (r.plateau_difference != 0)
    r.plateau_difference_sigmas =
        std::copysign(std::numeric_limits<double>::infinity(), r.plateau_difference);
  return r;
}

}  // namespace rheo::analysis
