#pragma once
// The LAMMPS lines that shear the box in in.run and in.resume ({{shear_fix_command}}):
// the seed's `fix 2 all deform 1 xy erate R remap v` under control "rate", fix
// rheo/control (src/lammps/fix_rheo_control.h, docs/control.md) under "stress" and
// "pressure", with the thermo columns of its outputs and, under "stress", the fix halt that
// ends the run at the point's strain (the rate, hence the step count, is an output).
// Built from validated numbers only, and checked against these forms before rendering.
#include <string>

#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"

namespace rheo {

// The ID of the shearing fix (the seed's "2"): its outputs are f_2[1..5] in the thermo rows.
inline constexpr const char* kShearFixId = "2";
// Thermo columns of fix rheo/control's vector: shear rate, y strain rate, volume fraction,
// status, accumulated shear strain (docs/control.md).
inline constexpr const char* kControlRateColumn = "f_2[1]";
inline constexpr const char* kControlDilationColumn = "f_2[2]";
inline constexpr const char* kControlPhiColumn = "f_2[3]";
inline constexpr const char* kControlStatusColumn = "f_2[4]";
inline constexpr const char* kControlStrainColumn = "f_2[5]";

std::string shear_fix_command(const LammpsSettings& settings, const DimensionlessPoint& point);

// in.approach's fix (templates/in.approach, docs/numerics.md "Warm starts"): the point's
// shear rate and, along phi, the compression or dilation to the point's phi over the run
// (fix rheo/control's volume_fraction keyword); ID "approach".
std::string approach_fix_command(const LammpsSettings& settings, const DimensionlessPoint& point);
bool is_approach_fix_command(const std::string& text);

// Whether `text` is one of the forms shear_fix_command produces (numbers in the number
// places, nothing else).
bool is_shear_fix_command(const std::string& text);

}  // namespace rheo
