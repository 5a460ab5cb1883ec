#pragma once
// The stopping rule of a shear run continued in chunks to a target error
// (docs/numerics.md "Stopping at a target error"): after each chunk, from the steady-state
// analysis of the whole series, stop or say how much strain to run next.
#include <string>

namespace rheo {

struct ChunkState {
  double strain = 0;            // strain reached
  double cut_strain = 0;        // start of the steady state (the analysis' cut)
  double relative_error = 0;    // standard error of eta_r / eta_r (NaN if unknown)
  bool no_plateau = false;      // the analysis found no steady state yet (biased mean)
  bool error_uncertain = false; // autocorrelation time not resolved yet: the error is a
                                // lower bound, so it cannot meet the target either
};

struct ChunkRule {
  double target_error = 0;      // relative standard error to reach
  double max_strain = 0;        // never more than this
  double first_strain = 0;      // the spec's `strain` (the first chunk)
  // Shortest averaging window (strain after the cut) whose error is trusted. The
  // autocorrelation-aware error of a shorter window underestimates the scatter of dense
  // points: at the seed's parameters, phi = 0.55 stopped at strain 1.5 with 2.8 % from
  // 0.5 strain of data, 3.0 combined sigmas from the seed protocol's 3-strain run (whose
  // own error, from 2 strain units, was 7.2 %). One strain unit: the rearrangement scale.
  double min_averaging_strain = 1.0;
};

struct ChunkDecision {
  bool stop = false;
  std::string reason;           // "target_error_met" or "max_strain_reached" when stop
  double next_strain = 0;       // strain of the next chunk when not stop
};

// strain_step: the strain of one timestep (the run stops within half a step of max_strain).
ChunkDecision decide_after_chunk(const ChunkState& state, const ChunkRule& rule, double strain_step);

}  // namespace rheo
