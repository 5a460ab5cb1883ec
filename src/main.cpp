// rheo-campaign: a virtual rheometer for dense suspensions on top of LAMMPS.
#include "cli/commands.h"

int main(int argc, char** argv) { return rheo::cli::main(argc, argv); }
