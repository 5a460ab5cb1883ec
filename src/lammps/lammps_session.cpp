#include "lammps/lammps_session.h"

#include "input.h"
#include "lammps.h"
#include "lammps/register_styles.h"

namespace rheo {

void run_lammps_stages(const std::vector<LammpsStage>& stages, MPI_Comm comm) {
  for (const auto& stage : stages) {
    std::vector<std::string> args = {"rheo-campaign", "-nocite", "-screen", "none",
                                     "-log",          stage.log_file};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    auto* lmp = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), comm);
    register_styles(lmp);
    lmp->input->file(stage.input_file.c_str());
    delete lmp;
  }
}

int lmp_main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  {
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    register_styles(lmp);
    lmp->input->file();  // -in file, or stdin
    delete lmp;
  }
  MPI_Finalize();
  return 0;
}

}  // namespace rheo
