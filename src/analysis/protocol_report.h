#pragma once
// `flow-curve` on protocol campaigns (docs/analysis.md, "Protocol reports"): the analysed
// runs grouped into replicas of one physical point, then oscillatory amplitude or
// frequency sweeps of G', G'' with the linear-regime limit, reversal summaries per phi,
// rate-step tables per point; as text and JSON. Pure functions.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/protocol_analysis.h"

namespace rheo::analysis {

// One analysed done run of the selection.
struct ProtocolRun {
  std::string point_hash;
  std::string replica_group;  // replica_group_key of its point JSON
  int replica = 0;
  double phi = 0;
  ProtocolAnalysis analysis;
  ReversalCurve reversal_curve;  // reversal runs: for the multi-replica analysis
};

// Mean of replica means; error for n >= 2 the larger of std/sqrt(n) and sqrt(sum se^2)/n
// (as combine_replicas), for n = 1 the run's own.
MeanWithError combine_replica_means(const std::vector<MeanWithError>& values);

// One physical oscillatory point, replicas combined; reduced units as OscillatoryResult.
struct ModuliRow {
  double phi = 0, angular_frequency = 0, strain_amplitude = 0;
  MeanWithError storage, loss, complex_viscosity, phase_angle_degrees, third_harmonic;
  std::size_t steady_cycles = 0;  // the fewest over its replicas
  bool few_steady_cycles = false; // some replica had fewer than min_steady_cycles
  std::vector<std::string> point_hashes;  // every replica analysed
};

enum class SweepKind { kAmplitude, kFrequency };

// The linear regime of an amplitude sweep: G'' within 5 % of its value at the smallest
// amplitude (the rheometer's usual tolerance on the plateau).
struct LinearLimit {
  bool defined = false;        // at least two amplitudes
  double strain_amplitude = 0; // the largest gamma_0 up to which every G'' stays within 5 %
  bool whole_sweep = false;    // no amplitude departs
  double departure = 0;        // the first departing amplitude: relative deviation of G''
  double departure_sigmas = 0; // ... and that deviation in combined standard errors
  double departure_amplitude = 0;
};
constexpr double kLinearTolerance = 0.05;

struct ModuliSweep {
  SweepKind kind = SweepKind::kAmplitude;
  double phi = 0;
  double fixed = 0;              // omega (amplitude sweep) or gamma_0 (frequency sweep)
  std::vector<ModuliRow> rows;   // by the varied variable
  LinearLimit linear_limit;      // amplitude sweeps only
};

// Groups by replica_group, then into sweeps: frequency sweeps per (phi, gamma_0) when
// omega varies and gamma_0 does not, else amplitude sweeps per (phi, omega). Runs whose
// analysis failed are left out (protocol_problems lists them).
std::vector<ModuliSweep> moduli_sweeps(const std::vector<ProtocolRun>& runs);
LinearLimit linear_limit(const std::vector<ModuliRow>& rows_by_amplitude);

// One physical reversal point, replicas combined with analyse_reversal_replicas.
struct ReversalRow {
  double phi = 0, reversal_strain = 0;
  MeanWithError forward;  // combine_replicas of the forward steady eta_r
  ReversalResponse response;
  std::vector<std::string> point_hashes;
};
std::vector<ReversalRow> reversal_rows(const std::vector<ProtocolRun>& runs,
                                       const ReversalOptions& options = {});

// "point HASH: why" for every run whose analysis failed (or whose reversal did).
std::vector<std::string> protocol_problems(const std::vector<ProtocolRun>& runs);

// Text tables (units in the headers) and the JSON of the same.
std::string moduli_sweeps_text(const std::vector<ModuliSweep>& sweeps);
std::string reversal_text(const std::vector<ReversalRow>& rows);
std::string steps_text(const std::vector<ProtocolRun>& runs);
nlohmann::json moduli_sweeps_json(const std::vector<ModuliSweep>& sweeps);
nlohmann::json reversal_rows_json(const std::vector<ReversalRow>& rows);

}  // namespace rheo::analysis
