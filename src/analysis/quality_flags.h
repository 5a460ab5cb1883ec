#pragma once
// Per-point quality flags. Their string names are stored in the database: never rename.
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "analysis/steady_state.h"

namespace rheo::analysis {

enum class QualityFlag {
  kNoPlateau,       // "no_plateau": the mean is biased (transient not over, drift, too short)
  kErrorUncertain,  // "error_uncertain": mean valid, its error a lower bound (kept in fits)
  kSoftContacts,    // "soft_contacts": mean overlap > 1 % of a (not the rate-independent limit)
  kInertia,         // "inertia": Stokes number > 0.1
  kFewParticles,    // "few_particles": a/L > 0.1
  kArrested,        // "arrested": under imposed stress the flow stopped (the stress is
                    // below the packing's yield stress); the rate's mean is no flow state
  kHistoryDependent,  // "history_dependent": a flow-curve row disagrees (> 2 combined s.e.)
                      // with a row of the same point reached by another history (warm
                      // starts up or down a chain, or a fresh start): hysteresis, set by
                      // the flow-curve report (history_check.h), never stored per run
};

using QualityFlags = std::set<QualityFlag>;

struct QualityThresholds {
  double max_overlap_over_a = 0.01;
  double max_stokes_number = 0.1;
  double max_a_over_L = 0.1;
};

// Unknown or non-finite inputs raise no flag (mean overlap is optional: not every run
// records it).
QualityFlags quality_flags(const SteadyStateEstimate& steady_state,
                           std::optional<double> mean_overlap_over_a, double stokes_number,
                           double a_over_L, const QualityThresholds& thresholds = {});

// Every flag but error_uncertain leaves a point out of the fits: its error is inflated
// instead (uncertain_error.h).
bool excludes_from_fits(QualityFlag flag);
QualityFlags fit_exclusion_flags(const QualityFlags& flags);  // those of `flags` that do

std::string to_string(QualityFlag flag);
std::optional<QualityFlag> parse_quality_flag(std::string_view name);

// Comma-separated, in enum order ("" for none); parse accepts the same, ignores spaces and
// throws std::invalid_argument for an unknown name.
std::string to_string(const QualityFlags& flags);
QualityFlags parse_quality_flags(std::string_view text);

}  // namespace rheo::analysis
