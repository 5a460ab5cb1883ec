#include "lammps/lammps_session.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "lammps/fix_stop_on_signal.h"
#include "modify.h"
#include "lammps/register_styles.h"
#include "library.h"
#include "update.h"

namespace rheo {

LammpsInstance::LammpsInstance(const std::string& log_file, MPI_Comm comm) {
  std::vector<std::string> args = {"rheo-campaign", "-nocite", "-screen", "none", "-log",
                                   log_file};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  auto* lmp = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), comm);
  register_styles(lmp);
  lmp_ = lmp;
}

LammpsInstance::~LammpsInstance() { delete static_cast<LAMMPS_NS::LAMMPS*>(lmp_); }

void LammpsInstance::file(const std::string& input_file) {
  static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->input->file(input_file.c_str());
}

void LammpsInstance::command(const std::string& line) {
  static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->input->one(line);
}

namespace {
constexpr const char* kStopFixId = "rheo_stop";

bool is_run_command(const std::string& line) {
  const auto first = line.find_first_not_of(" \t");
  return first != std::string::npos && line.compare(first, 4, "run ") == 0;
}
}  // namespace

void LammpsInstance::file_stopping_on_signal(const std::string& input_file,
                                             long long check_every) {
  std::ifstream in(input_file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::size_t run = lines.size();
  while (run > 0 && !is_run_command(lines[run - 1])) --run;
  if (run == 0) throw std::runtime_error(input_file + " has no run command");
  std::ostringstream head;
  for (std::size_t k = 0; k + 1 < run; ++k) head << lines[k] << "\n";
  lammps_commands_string(lmp_, head.str().c_str());
  command(std::string("fix ") + kStopFixId + " all rheo/stop_on_signal " +
          std::to_string(check_every));
  for (std::size_t k = run - 1; k < lines.size(); ++k) command(lines[k]);
}

int LammpsInstance::stopped_by_signal() const {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
  const int index = lmp->modify->find_fix(kStopFixId);
  if (index < 0) return 0;
  return static_cast<LAMMPS_NS::FixStopOnSignal*>(lmp->modify->fix[index])->stop_signal();
}

double LammpsInstance::compute_scalar(const std::string& id) {
  void* value = lammps_extract_compute(lmp_, id.c_str(), LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR);
  return value ? *static_cast<double*>(value) : 0.0;
}

double LammpsInstance::fix_vector(const std::string& id, int index) {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
  const int ifix = lmp->modify->find_fix(id);
  if (ifix < 0 || !lmp->modify->fix[ifix]->vector_flag) return NAN;
  return lmp->modify->fix[ifix]->compute_vector(index);
}

long long LammpsInstance::current_step() const {
  return static_cast<long long>(static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->update->ntimestep);
}

void LammpsInstance::flush_log() {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
  if (lmp->logfile) std::fflush(lmp->logfile);
}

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
