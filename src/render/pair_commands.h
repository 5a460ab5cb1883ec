#pragma once
// The pair lines of in.run and in.resume ({{pair_commands}}): the seed's
//   pair_style hybrid/overlay granular lubricate/bmpoly eta_f 1 1 h_min h_cut 1 0
//   pair_coeff * * granular hooke k_n 0 tangential linear_history k_t 0 mu
//   pair_coeff * * lubricate/bmpoly
// under friction_model "constant"; granular/clm in place of granular, with its
// frictional-contact counts (compute friction), under "critical_load"; and yukawa/colloid
// overlaid under "repulsion", one amplitude and cutoff per type pair
// (spec/repulsion_coefficients.h, docs/physics.md). Only the terms a scene's physics uses.
// Built from validated numbers only, and checked against these forms before rendering.
#include <string>

#include "spec/lammps_settings.h"

namespace rheo {

std::string pair_commands(const LammpsSettings& settings);

// Whether `text` is made of the lines pair_commands produces (numbers in the number places).
bool is_pair_commands(const std::string& text);

}  // namespace rheo
