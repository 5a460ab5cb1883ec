// `rheo-campaign worker DIR`: internal; runs one point's rendered inputs in DIR. Started
// by `run` as its own process (or under mpirun for a multi-rank point), so that a LAMMPS
// error, which ends the process, ends only this point.
//
// Stages: in.create in one LAMMPS instance, then a check of the packing's largest contact
// overlap (creation.json; above kMaxCreationOverlap the worker fails the point); in.run in
// a fresh instance, and with target_error the same run continued in chunks until the
// relative standard error of eta_r meets the target or max_strain is reached (stop.json).
// docs/numerics.md explains both. A killed point retried from its restart file runs
// in.resume instead of both stages, and continues the same chunks (docs/scaling.md).
#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/rheology_quantities.h"
#include "cli/commands.h"
#include "lammps/lammps_session.h"
#include "run/chunk_stopping.h"
#include "run/log_parser.h"
#include "run/restart_resume.h"
#include "run/run_summary.h"
#include "spec/lammps_mapping.h"
#include "spec/parameter_keys.h"

namespace rheo::cli {
namespace {

// point.json (canonical point JSON written by the runner) back into a point.
DimensionlessPoint read_point(const char* path) {
  std::ifstream in(path);
  const auto json = nlohmann::ordered_json::parse(in);
  DimensionlessPoint point;
  for (const auto& key : parameter_keys()) {
    if (!json.contains(key.name)) continue;
    set_parameter(point, key.name, parse_parameter_value(key, json[key.name], key.name));
  }
  if (json.contains("replica")) point.replica = json["replica"].get<int>();
  return point;
}

void write_json(const char* path, const nlohmann::json& json) {
  std::ofstream(std::string(path) + ".partial") << json.dump(1) << "\n";
  std::rename((std::string(path) + ".partial").c_str(), path);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Largest contact overlap of the packing, in units of a: granular hooke without damping
// gives the normal force k_n delta for each touching pair (compute pair/local force).
double max_overlap(LammpsInstance& lmp, const LammpsSettings& s) {
  lmp.command("compute rheo_pairs all pair/local force");
  lmp.command("compute rheo_fmax all reduce max c_rheo_pairs");
  lmp.command("thermo_style custom step ke c_rheo_fmax");
  lmp.command("run 0 post no");
  const double force = lmp.compute_scalar("rheo_fmax");  // -1e20 when nothing touches
  return std::max(0.0, force) / s.k_n / s.radius_small;
}

int create_stage(const DimensionlessPoint& point, const LammpsSettings& s, MPI_Comm comm,
                 int rank) {
  const auto start = std::chrono::steady_clock::now();
  LammpsInstance lmp("create.log", comm);
  lmp.file("in.create");
  const long long steps = lmp.current_step();
  const double wall = seconds_since(start);
  const double overlap = max_overlap(lmp, s);
  const bool ok = overlap <= kMaxCreationOverlap;
  if (rank == 0) {
    write_json("creation.json", {{"max_overlap", overlap},
                                 {"overlap_bound", kMaxCreationOverlap},
                                 {"compressed", s.compress_steps > 0},
                                 {"steps", steps},
                                 {"wall_seconds", wall}});
    std::printf("creation: %lld steps, %.1f s, max overlap %.3g a (bound %.3g a)\n", steps,
                wall, overlap, kMaxCreationOverlap);
    if (!ok)
      std::fprintf(stderr,
                   "packing creation failed: max overlap %.3g a after %lld steps is above "
                   "the bound %.3g a (phi = %g is too close to jamming for this protocol)\n",
                   overlap, steps, kMaxCreationOverlap, point.phi);
    std::fflush(stdout);
  }
  return ok ? 0 : 3;
}

// input: in.run, or in.resume for a point continued from its restart file; either way the
// chunks decide on the whole series, the parts logged before a kill (run.part<k>.log)
// joined with run.log, as the runner will store it.
int shear_stage(const DimensionlessPoint& point, const LammpsSettings& s, MPI_Comm comm,
                int rank, const char* input) {
  LammpsInstance lmp("run.log", comm);
  lmp.file(input);
  if (!(point.target_error > 0)) return 0;
  const bool resumed = std::strcmp(input, "in.resume") == 0;

  const double max_strain = point.max_strain > 0 ? point.max_strain : 10 * point.strain;
  const double strain_per_step = s.shear_rate * s.timestep;
  std::string reason;
  double rel_error = NAN, eta_r = NAN, strain = 0;
  int chunks = 1;
  while (true) {
    lmp.flush_log();
    int decision = 0;  // 0 continue, 1 stop; decided on rank 0 and broadcast
    double next_strain = 0;
    if (rank == 0) {
      const auto series = joined_stress_series(".", s.timestep);
      strain = series.samples.empty() ? 0 : series.samples.back().step * strain_per_step;
      if (auto unstable = instability_reason(series, s)) {
        reason = "unstable";
        decision = 1;
      } else {
        const auto run = analysis::analyse_run(series, s.shear_rate, s.fluid_viscosity);
        eta_r = run.quantities.eta_r.mean;
        rel_error = std::abs(run.quantities.eta_r.std_error / eta_r);
        const ChunkDecision next = decide_after_chunk(
            {strain, run.steady_state.cut_strain, rel_error, run.steady_state.no_plateau,
             run.steady_state.error_uncertain},
            {point.target_error, max_strain, point.strain}, strain_per_step);
        decision = next.stop ? 1 : 0;
        reason = next.reason;
        next_strain = next.next_strain;
      }
      std::printf("chunk %d: strain %.3f, eta_r %.4g, relative error %.3g (target %.3g)%s\n",
                  chunks, strain, eta_r, rel_error, point.target_error,
                  decision ? (", stop: " + reason).c_str() : "");
      std::fflush(stdout);
    }
    MPI_Bcast(&decision, 1, MPI_INT, 0, comm);
    MPI_Bcast(&next_strain, 1, MPI_DOUBLE, 0, comm);
    if (decision) break;
    const long long steps = std::max(1LL, std::llround(next_strain / strain_per_step));
    // `pre yes` (the default): fix deform derives its tilt schedule and box rate at setup
    // from this run's first and last step. With `pre no` a chunk kept the schedule of the
    // run before: the tilt jumped back to that run's start and swept it again over this
    // chunk's length (seen with xy in the thermo output).
    lmp.command(fmt::format("run {} post no", steps));
    ++chunks;
  }
  if (rank == 0)
    write_json("stop.json", {{"stop_reason", reason},
                             {"target_error", point.target_error},
                             {"max_strain", max_strain},
                             {"strain", strain},
                             {"chunks", chunks},  // of this attempt
                             {"resumed", resumed},
                             {"relative_error", std::isfinite(rel_error)
                                                    ? nlohmann::json(rel_error)
                                                    : nlohmann::json(nullptr)}});
  return 0;
}

}  // namespace

int worker_main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: rheo-campaign worker POINT_DIR\n");
    return 2;
  }
  if (chdir(argv[1]) != 0) {
    std::fprintf(stderr, "worker: cannot enter %s: %s\n", argv[1], std::strerror(errno));
    return 2;
  }
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int status = 0;
  if (access("in.resume", R_OK) == 0 && access("point.json", R_OK) == 0) {
    // A killed point continued from its newest restart file (docs/scaling.md), with the
    // rest of its chunks when it runs to a target error.
    const DimensionlessPoint point = read_point("point.json");
    status = shear_stage(point, map_to_lammps(point), MPI_COMM_WORLD, rank, "in.resume");
  } else if (access("in.resume", R_OK) == 0) {
    run_lammps_stages({{"in.resume", "run.log"}}, MPI_COMM_WORLD);
  } else if (access("point.json", R_OK) != 0) {
    // A folder rendered by hand (rheo-campaign render): the two stages as they are.
    run_lammps_stages({{"in.create", "create.log"}, {"in.run", "run.log"}}, MPI_COMM_WORLD);
  } else {
    const DimensionlessPoint point = read_point("point.json");
    const LammpsSettings settings = map_to_lammps(point);
    status = create_stage(point, settings, MPI_COMM_WORLD, rank);
    if (status == 0) status = shear_stage(point, settings, MPI_COMM_WORLD, rank, "in.run");
  }
  MPI_Finalize();
  return status;
}

}  // namespace rheo::cli
