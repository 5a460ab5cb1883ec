#pragma once
// The strain between restart files of a shear run (`run --restart-every`).
namespace rheo {

// Largest interval accepted: far beyond any run (an interval at or beyond the run's strain
// writes no restart file; 0 says so directly).
inline constexpr double kMaxRestartEveryStrain = 1e6;

// Throws InputError("--restart-every", value, why) unless 0 <= strain <= 1e6 (NaN and
// infinities included: 1e300 overflowed the conversion to steps, and NaN passed CLI11's
// range check).
void check_restart_every(double strain);

}  // namespace rheo
