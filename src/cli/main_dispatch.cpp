#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "lammps/lammps_session.h"

namespace rheo::cli {
int main(int argc, char** argv) {
  // `lmp` and `worker` take LAMMPS-style arguments verbatim, so they bypass CLI11.
  if (argc >= 2 && std::strcmp(argv[1], "lmp") == 0) return lmp_main(argc - 1, argv + 1);
  if (argc >= 2 && std::strcmp(argv[1], "worker") == 0) return worker_main(argc - 1, argv + 1);
  std::puts("rheo-campaign: not yet");
  return 0;
}
}  // namespace rheo::cli
