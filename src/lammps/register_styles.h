#pragma once
// Registers rheo-campaign's own LAMMPS styles (lubricate/bmpoly, granular/clm,
// fix rheo/stop_on_signal, fix rheo/control) in a LAMMPS instance.
// Must be called for every new instance and again after every `clear`.
namespace LAMMPS_NS {
class LAMMPS;
}

namespace rheo {
void register_styles(LAMMPS_NS::LAMMPS* lmp);
}
