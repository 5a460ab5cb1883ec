#pragma once
// Shared by the tests that drive LAMMPS with our styles (tests/lammps/test_*.cpp): an
// instance with the styles registered, and `rheo-campaign lmp` in a subprocess for inputs
// that must fail (a LAMMPS error ends the process: no exceptions in this build).
#include <mpi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "compute.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "lammps/register_styles.h"
#include "modify.h"

namespace rheo::test {

// One LAMMPS instance on MPI_COMM_WORLD with rheo-campaign's styles registered.
// RHEO_TEST_SCREEN=1 shows LAMMPS's output (its errors end the process silently).
struct Lmp {
  LAMMPS_NS::LAMMPS* lmp;
  Lmp() {
    const char* screen = std::getenv("RHEO_TEST_SCREEN") ? "/dev/stderr" : "none";
    const char* args[] = {"test", "-log", "none", "-screen", screen, "-nocite"};
    lmp = new LAMMPS_NS::LAMMPS(6, const_cast<char**>(args), MPI_COMM_WORLD);
    rheo::register_styles(lmp);
  }
  ~Lmp() { delete lmp; }
  Lmp(const Lmp&) = delete;
  Lmp& operator=(const Lmp&) = delete;
  void cmd(const std::string& line) { lmp->input->one(line.c_str()); }
  void cmds(const std::vector<std::string>& lines) {
    for (const auto& l : lines) cmd(l);
  }
  LAMMPS_NS::Fix* fix(const std::string& id) {
    return lmp->modify->fix[lmp->modify->find_fix(id)];
  }
  LAMMPS_NS::Compute* compute(const std::string& id) {
    return lmp->modify->compute[lmp->modify->find_compute(id)];
  }
};

// Commands that place n + n bidisperse spheres (radii 1.4 and 1, density 1: LAMMPS types 1
// and 2, seeds 123456 and 123457) at random in a periodic box of side `side` tilted by `xy`,
// and relax them with pair granular and the creation's drag (in.create, shortened) for
// `steps` steps of 0.001.
inline std::vector<std::string> random_packing_commands(double side, double xy, int n,
                                                        int steps) {
  const std::string l = std::to_string(side);
  return {"atom_style sphere", "comm_modify mode single vel yes", "boundary p p p",
          "region reg prism 0 " + l + " 0 " + l + " 0 " + l + " " + std::to_string(xy) +
              " 0 0 units box",
          "create_box 2 reg",
          "create_atoms 1 random " + std::to_string(n) + " 123456 NULL",
          "create_atoms 2 random " + std::to_string(n) + " 123457 NULL",
          "set type 1 diameter 2.8", "set type 2 diameter 2", "set type 1 density 1",
          "set type 2 density 1", "pair_style granular",
          "pair_coeff * * hooke 10000 0 tangential linear_history 7000 0 0.1",
          "timestep 0.001", "fix 1 all nve/sphere", "fix 2 all viscous 1.88496 scale 1 1.4",
          "run " + std::to_string(steps)};
}

// A file name under /tmp unique to this test process: "<tag>_<pid>_<name>".
inline std::string temp_path(const std::string& tag, const std::string& name) {
  return "/tmp/rheo_test_" + tag + "_" + std::to_string(getpid()) + "_" + name;
}

// rheo-campaign next to this test executable (both are in the build folder).
inline std::string rheo_campaign_binary() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  const std::string self(buf, n > 0 ? n : 0);
  return self.substr(0, self.rfind('/')) + "/rheo-campaign";
}

// Runs `rheo-campaign lmp` on `input` (written to a temporary file); returns its exit
// status, with its output in *text.
inline int run_lmp(const std::string& input, std::string* text) {
  const std::string in = temp_path("lmp", "input.in");
  std::ofstream(in) << input;
  const std::string command =
      rheo_campaign_binary() + " lmp -in " + in + " -log none -nocite 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char buf[512];
  text->clear();
  while (fgets(buf, sizeof(buf), pipe)) *text += buf;
  const int status = pclose(pipe);
  std::remove(in.c_str());
  return status;
}

}  // namespace rheo::test
