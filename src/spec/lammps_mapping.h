#pragma once
// Dimensionless point -> LAMMPS quantities, in the seed's units (a = 1, rho = 1,
// k_n = 1e4). Pure: no I/O, no validation (the spec parser validates every point it
// produces, including the checks that need these settings). Formulas: docs/spec.md.
#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"

namespace rheo {

// Duration of the creation stage in LAMMPS time units (the seed's 1e6 steps of 1e-4).
inline constexpr double kCreateDuration = 100.0;
// Strain between two stress outputs of the shear run (the seed: thermo 10000 at
// erate 1e-3 and dt 1e-4).
inline constexpr double kStressOutputStrain = 0.001;
// Number of thermo lines the creation stage prints (the seed: 1e6 steps / 10000).
inline constexpr double kCreateThermoLines = 100.0;
// Packings denser than this are not made by random insertion at the target phi (which
// jams with deep overlaps near random close packing) but inserted at kCreatePhi, relaxed,
// compressed to phi frictionlessly over kCompressDuration and relaxed at fixed volume for
// kSettleDuration (time units), docs/numerics.md. The seed's phi = 0.5 is made as in the seed.
inline constexpr double kCompressAbovePhi = 0.5;
inline constexpr double kCreatePhi = 0.3;
inline constexpr double kCompressDuration = 100.0;
inline constexpr double kSettleDuration = 50.0;
// "auto" creation timestep: this fraction of the small-small contact time (the usual DEM
// resolution; the creation has neither lubrication nor a measured stress).
inline constexpr double kCreationContactFraction = 1.0 / 50;
// Largest contact overlap (units of the small radius a) a created packing may keep.
inline constexpr double kMaxCreationOverlap = 0.01;

LammpsSettings map_to_lammps(const DimensionlessPoint& point);

}  // namespace rheo
