#pragma once
// The analysis of one time-dependent shear run (docs/analysis.md, "Protocol runs"): an
// oscillation's steady-cycle moduli in units of eta_f omega, a reversal's forward steady
// eta_r and its transient after the reversal, the per-step means of a rate-step program.
// Built on analyse_oscillation, analyse_reversal and analyse_run; pure functions.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/autocorrelated_mean.h"
#include "analysis/oscillatory_moduli.h"
#include "analysis/reversal_response.h"
#include "analysis/rheology_quantities.h"
#include "analysis/stress_series.h"
#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"
#include "spec/shear_protocol.h"

namespace rheo::analysis {

// What the run did in time, in LAMMPS units. The protocol starts at time 0.
struct ProtocolDescription {
  ShearProtocol protocol = ShearProtocol::steady;
  double shear_rate = 0;         // R: the (forward, first-step) rate; oscillatory: omega
  double angular_frequency = 0;  // oscillatory: omega
  double strain_amplitude = 0;   // oscillatory: gamma_0
  double cycles = 0;             // oscillatory: cycles run
  double reversal_strain = 0;    // reversal: gamma_1, the forward strain
  double step_factor = 0;        // steps: the rate alternates R, f R, R, ...
  double step_strain = 0;        // steps: path strain of each step
  double strain = 0;             // the point's strain (reversal: after the reversal)
};

ProtocolDescription protocol_description(const DimensionlessPoint& point,
                                         const LammpsSettings& settings);

// The same from a stored point's canonical JSON (keys as DimensionlessPoint's; absent =
// default) and its stored shear rate (settings.shear_rate; omega when oscillatory).
// std::invalid_argument for text that is no JSON object or an unknown protocol name.
ProtocolDescription protocol_description_from_json(const std::string& point_json,
                                                   double shear_rate);

struct ProtocolOptions {
  OscillatoryOptions oscillatory;
  ReversalOptions reversal;
  SteadyStateOptions steady;  // the forward part of a reversal
};

// Oscillatory: the moduli in units of eta_f omega (G''/(eta_f omega) = eta'/eta_f, directly
// comparable with a steady eta_r), |eta*| in units of eta_f, delta in degrees.
struct OscillatoryResult {
  OscillatoryAnalysis moduli;  // in the stress unit of the series (per unit strain)
  double modulus_unit = 0;     // eta_f omega
  MeanWithError storage, loss;        // G'/(eta_f omega), G''/(eta_f omega)
  MeanWithError complex_viscosity;    // |eta*| / eta_f
  MeanWithError phase_angle_degrees;  // delta
  MeanWithError third_harmonic;       // I_3 / I_1
  MeanWithError odd_harmonic_share;   // sqrt(sum_{n odd >= 3} I_n^2) / I_1
  MeanWithError even_harmonic_share;
};

// One replica's reversal curve: eta_r = sigma_xy / (eta_f gdot) against the strain since
// the reversal gamma_1 - strain(t), the samples after the rate changed sign.
struct ReversalCurve {
  RunRheology forward;        // analyse_run of the samples before the reversal
  std::vector<double> strain; // since the reversal, strictly increasing
  std::vector<double> eta_r;
};

struct ReversalResult {
  ReversalCurve curve;
  ReversalResponse response;  // analyse_reversal of this one replica
};

// One step of a rate-step program.
struct RateStep {
  int index = 0;            // 0, 1, ...: rates R, f R, R, ...
  double rate = 0;          // the mean rate over its second half (imposed, or measured)
  double start_strain = 0;  // path strain (integral of |gdot|) at its start
  std::size_t n_samples = 0;
  double initial_eta_r = 0;  // the step's first sample: just after the switch
  AutocorrelatedMean end;    // eta_r over the second half of the step's strain
  double transient = 0;      // initial - end.mean: the overshoot (> 0) or undershoot
  bool complete = false;     // the series covers the whole step
};

// Where a time falls in a rate-step program: the step, its imposed rate and the path strain
// (integral of |gdot|) up to that time. description.shear_rate and step_strain positive.
struct StepPosition {
  int index = 0;
  double rate = 0;
  double path_strain = 0;
};
StepPosition step_position(const ProtocolDescription& description, double time);

struct StepsResult {
  std::vector<RateStep> steps;
};

struct ProtocolAnalysis {
  std::string error;  // non-empty: the run cannot be analysed (why)
  bool ok() const { return error.empty(); }
  ProtocolDescription description;
  double eta_f = 0;
  std::optional<OscillatoryResult> oscillatory;
  std::optional<ReversalResult> reversal;
  std::optional<StepsResult> steps;
};

// Never throws for bad data: error says why (steady protocol, no samples, parameters not
// positive, the analyses' own refusals).
ProtocolAnalysis analyse_protocol(const StressSeries& series,
                                  const ProtocolDescription& description, double eta_f,
                                  const ProtocolOptions& options = {});

// The reversal curve of one run (shared by analyse_protocol and multi-replica reports);
// error non-empty when the run has no forward or no reversed samples.
ReversalCurve reversal_curve(const StressSeries& series, const ProtocolDescription& description,
                             double eta_f, const SteadyStateOptions& options,
                             std::string* error);

// analyse_reversal of replica curves: each interpolated linearly onto the first's strain
// grid (clipped to the range they all cover), the steady value combine_replicas of their
// forward runs.
ReversalResponse analyse_reversal_replicas(const std::vector<ReversalCurve>& curves,
                                           const ReversalOptions& options = {});

// The record stored under analysis_json["protocol"]: kind, parameters, and per kind the
// results (docs/analysis.md, "Protocol runs"); {"kind", "error"} when not ok. Non-finite
// numbers as null.
nlohmann::json protocol_json(const ProtocolAnalysis& analysis);

// The point's main eta_r and error: oscillatory |eta*|/eta_f over the steady cycles;
// reversal the forward steady eta_r; steps the first step's end mean. Empty when not ok.
std::optional<MeanWithError> protocol_eta_r(const ProtocolAnalysis& analysis);

}  // namespace rheo::analysis
