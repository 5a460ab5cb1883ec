#include "lammps/register_styles.h"

#include "force.h"
#include "lammps.h"
#include "lammps/fix_rheo_control.h"
#include "lammps/fix_stop_on_signal.h"
#include "lammps/pair_cohesion.h"
#include "lammps/pair_granular_clm.h"
#include "lammps/pair_lubricate_bmpoly_simd.h"
#include "modify.h"

namespace rheo {

// Debian's LAMMPS has no PLUGIN package; its style maps are public, so a style compiled
// into our binary is added the way LAMMPS adds its own at construction. lubricate/bmpoly's
// creator picks the reference style or a vector variant for the CPU.
void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->pair_map)["lubricate/bmpoly"] = &LAMMPS_NS::create_pair_lubricate_bmpoly;
  (*lmp->force->pair_map)["granular/clm"] = &LAMMPS_NS::PairGranularCLM::creator;
  (*lmp->force->pair_map)["cohesion"] = &LAMMPS_NS::PairCohesion::creator;
  (*lmp->modify->fix_map)["rheo/stop_on_signal"] = &LAMMPS_NS::FixStopOnSignal::creator;
  (*lmp->modify->fix_map)["rheo/control"] = &LAMMPS_NS::FixRheoControl::creator;
}

}  // namespace rheo
