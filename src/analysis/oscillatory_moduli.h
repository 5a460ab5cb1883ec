#pragma once
// Oscillatory shear gamma(t) = gamma_0 sin(omega (t - t0)): per cycle the Fourier
// coefficients of the shear stress, the first-harmonic moduli G', G'', |G*|, delta, |eta*|,
// the relative harmonic intensities I_n/I_1, the odd (nonlinear) and even (asymmetry) shares
// and the Chebyshev e_3, v_3; over the steady cycles their means with cycle-to-cycle errors,
// after leading transient cycles are detected and dropped (docs/analysis.md, "Oscillatory
// shear"). Pure functions; moduli are in the stress unit of the input (per unit strain).
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/cycle_statistics.h"
#include "analysis/stress_series.h"

namespace rheo::analysis {

struct OscillatoryProtocol {
  double strain_amplitude = 0;   // gamma_0 > 0
  double angular_frequency = 0;  // omega > 0, in radians per time unit of the series
  double phase_origin = 0;       // t0: the strain is gamma_0 sin(omega (t - t0))
};

struct OscillatoryOptions {
  std::size_t max_harmonic = 9;           // highest harmonic fitted (>= 3); clipped below Nyquist
  std::size_t min_samples_per_cycle = 8;  // coarser sampling is an error (>= 7)
  double max_gap_factor = 1.5;  // a cycle is whole if no gap exceeds this x the median spacing
  double transient_sigmas = 3.0;          // k of the transient test (cycle_statistics.h)
  std::size_t min_steady_cycles = 3;      // fewer steady cycles: few_steady_cycles
};

// One whole cycle [t0 + k T, t0 + (k + 1) T), T = 2 pi / omega. With sigma(t) ~ c_0 +
// sum_n (a_n sin(n theta) + b_n cos(n theta)), theta = omega (t - t0):
struct CycleModuli {
  long long index = 0;        // k
  double start_time = 0;      // t0 + k T
  std::size_t n_samples = 0;
  double storage_modulus = 0;    // G' = a_1 / gamma_0 (in phase with the strain)
  double loss_modulus = 0;       // G'' = b_1 / gamma_0 (in phase with the rate)
  double complex_modulus = 0;    // |G*| = sqrt(G'^2 + G''^2) = I_1 / gamma_0
  double phase_angle = 0;        // delta = atan2(G'', G'), radians; 0 solid, pi/2 liquid
  double complex_viscosity = 0;  // |eta*| = |G*| / omega
  double mean_stress = 0;        // c_0 (zero for a symmetric material)
  std::vector<double> sine;      // a_n, n = 0 .. max_harmonic (a_0 = 0)
  std::vector<double> cosine;    // b_n, n = 0 .. max_harmonic (b_0 = c_0)
  std::vector<double> relative_intensity;  // I_n / I_1, I_n = sqrt(a_n^2 + b_n^2); [0] = |c_0|/I_1
  double third_relative_intensity = 0;     // I_3 / I_1
  double odd_harmonic_share = 0;   // sqrt(sum_{n odd >= 3} I_n^2) / I_1
  double even_harmonic_share = 0;  // sqrt(sum_{n even >= 2} I_n^2) / I_1
  double e3 = 0;  // Chebyshev elastic e_3 = -a_3 / gamma_0 (> 0: strain stiffening in a cycle)
  double v3 = 0;  // Chebyshev viscous v_3 = b_3 / (gamma_0 omega) (> 0: thickening in a cycle)
  double residual_rms = 0;  // rms stress the harmonics up to max_harmonic leave unexplained
};

struct HarmonicStatistic {
  std::size_t order = 0;              // n = 2 .. max_harmonic
  CycleStatistic relative_intensity;  // over the steady cycles of the per-cycle I_n / I_1
  // |mean (a_n, b_n)| / |mean (a_1, b_1)| over the steady cycles: noise averages out of the
  // coefficients, so a harmonic of noise alone is much smaller here than in the mean above.
  double coherent_relative_intensity = 0;
};

// Means over the steady cycles, each with its cycle-to-cycle error.
struct SteadyModuli {
  CycleStatistic storage_modulus, loss_modulus, complex_modulus, phase_angle,
      complex_viscosity, mean_stress, third_relative_intensity, odd_harmonic_share,
      even_harmonic_share, e3, v3;
  std::vector<HarmonicStatistic> harmonics;  // n = 2 .. max_harmonic
};

struct OscillatoryAnalysis {
  std::string error;  // non-empty: the input cannot be analysed (why); nothing else is set
  bool ok() const { return error.empty(); }

  double period = 0;                // T = 2 pi / omega
  std::size_t max_harmonic = 0;     // highest harmonic fitted (options, clipped below Nyquist)
  std::size_t n_partial_cycles = 0; // cycles the series touches but does not cover (unused)
  std::vector<CycleModuli> cycles;  // every whole cycle, in time order
  std::size_t n_transient = 0;      // leading whole cycles dropped as transient
  std::size_t n_steady = 0;         // cycles.size() - n_transient
  bool transient_at_limit = false;  // still transient with only 2 later cycles left
  bool few_steady_cycles = false;   // n_steady < min_steady_cycles
  SteadyModuli steady;
};

// time strictly increasing, shear_stress sigma_xy = -P_xy (the particle stress; LAMMPS
// prints P = -sigma) of the same length. Never throws for bad data: error says why.
OscillatoryAnalysis analyse_oscillation(const std::vector<double>& time,
                                        const std::vector<double>& shear_stress,
                                        const OscillatoryProtocol& protocol,
                                        const OscillatoryOptions& options = {});

// The same on a stored series: time = sample time, sigma_xy = -P_xy.
OscillatoryAnalysis analyse_oscillation(const StressSeries& series,
                                        const OscillatoryProtocol& protocol,
                                        const OscillatoryOptions& options = {});

}  // namespace rheo::analysis
