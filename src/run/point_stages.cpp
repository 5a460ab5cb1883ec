// The two stages of a point's worker, in its folder (render/point_folder.h):
//
// create_stage runs in.create in one LAMMPS instance, then checks the packing's largest
// contact overlap (creation.json; above kMaxCreationOverlap the point fails).
// shear_stage runs in.run (or in.resume) in a fresh instance, and with target_error the
// same run continued in chunks until the relative standard error of eta_r meets the target
// or max_strain is reached (stop.json). docs/numerics.md explains both. SIGTERM, SIGINT or
// SIGHUP ends the shear run at its next thermo row, where restart.<step> is written
// (docs/scaling.md).
#include "run/point_stages.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/rheology_quantities.h"
#include "lammps/lammps_session.h"
#include "lammps/stop_request.h"
#include "render/control_commands.h"
#include "render/point_folder.h"
#include "run/chunk_stopping.h"
#include "run/control_status.h"
#include "run/file_text.h"
#include "run/log_parser.h"
#include "run/restart_resume.h"
#include "run/run_summary.h"
#include "run/worker_exit_status.h"
#include "spec/lammps_mapping.h"

namespace rheo {
namespace {


// Written whole or not at all: the runner may read it at any moment.
void write_json(const char* path, const nlohmann::json& json) {
  const std::string partial = std::string(path) + ".partial";
  std::ofstream out(partial);
  out << json.dump(1) << "\n";
  if (!out.flush() || std::rename(partial.c_str(), path) != 0)
    std::fprintf(stderr, "worker: cannot write %s: %s\n", path, std::strerror(errno));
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

// The stop signal received by any rank, 0 if none (every rank gets the same answer).
int any_rank_stop_signal(MPI_Comm comm) {
  int local = local_stop_signal(), any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, comm);
  return any;
}

// A stop signal ended the shear run: its state goes to restart.<step>, which a rerun of
// the point continues from (the log has its thermo row at that step, so the runner counts
// the file as complete).
int interrupted(LammpsInstance& lmp, int rank, int signal) {
  const long long step = lmp.current_step();
  // noinit: without it, this LAMMPS rebuilds the ghosts before fix NEIGH_HISTORY copies the
  // contact springs out of the neighbour list, and springs across a periodic boundary are
  // lost (seen with pair granular and granular/clm: 6-9 of ~300 per file).
  lmp.command("write_restart " + restart_file(step) + " noinit");
  lmp.flush_log();
  if (rank == 0) {
    std::printf("interrupted by signal %d at step %lld: restart.%lld written\n", signal, step,
                step);
    std::fflush(stdout);
  }
  return kWorkerInterrupted;
}

// fix rheo/control's state now (f_2[1..5]); NaN members without the fix.
struct ControlState {
  ControlStatus status = ControlStatus::running;
  double shear_rate = NAN, volume_fraction = NAN, strain = NAN;
};
ControlState control_state(LammpsInstance& lmp) {
  return {control_status_from(lmp.fix_vector(kShearFixId, 3)), lmp.fix_vector(kShearFixId, 0),
          lmp.fix_vector(kShearFixId, 2), lmp.fix_vector(kShearFixId, 4)};
}

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// control.json, and the worker's exit status when the controller ended the run: 0 for an
// arrested flow (a result, flagged), kWorkerControlFailed for a target it cannot hold.
std::optional<int> record_control(LammpsInstance& lmp, const DimensionlessPoint& point,
                                  const LammpsSettings& s, int rank) {
  ControlState c = control_state(lmp);
  // A run that reached its strain with the rate at the cap did not reach its stress either:
  // the fix's 10 time constants at the cap (its own status 2) can be 100 strains there.
  if (point.control == ControlMode::stress && c.status == ControlStatus::running &&
      c.shear_rate >= s.max_shear_rate * (1 - 1e-9))
    c.status = ControlStatus::rate_cap;
  const std::string failure =
      control_failure_reason(c.status, c.shear_rate, c.volume_fraction);
  if (rank == 0) {
    write_json(kControlRecordFile, {{"control", to_string(point.control)},
                                    {"status", to_string(c.status)},
                                    {"reason", failure},
                                    {"shear_rate", finite_or_null(c.shear_rate)},
                                    {"volume_fraction", finite_or_null(c.volume_fraction)},
                                    {"strain", finite_or_null(c.strain)}});
    if (c.status != ControlStatus::running)
      std::printf("control: %s at strain %.4g (shear rate %.4g, phi %.4g)\n",
                  to_string(c.status), c.strain, c.shear_rate, c.volume_fraction);
    if (!failure.empty()) std::fprintf(stderr, "%s\n", failure.c_str());
    std::fflush(stdout);
  }
  if (!failure.empty()) return kWorkerControlFailed;
  if (c.status == ControlStatus::arrested) return 0;
  return std::nullopt;
}

// A chain's point ends by writing its final state for the next point (docs/spec.md, "Warm
// starts"); noinit as in interrupted(). The other points write nothing.
int finished(LammpsInstance& lmp, const DimensionlessPoint& point) {
  if (point.start == StartMode::continued)
    lmp.command(std::string("write_restart ") + kFinalStateFile + " noinit");
  return 0;
}

// The volume fraction at the approach's first and last thermo rows (f_approach[3]).
std::pair<double, double> approach_volume_fractions() {
  const auto log = parse_lammps_log(read_file_text(kApproachLogFile));
  for (auto block = log.blocks.rbegin(); block != log.blocks.rend(); ++block) {
    const auto phi = block->column_index("f_approach[3]");
    if (phi && !block->rows.empty())
      return {block->rows.front()[*phi], block->rows.back()[*phi]};
  }
  return {NAN, NAN};
}

}  // namespace

int create_stage(const DimensionlessPoint& point, const LammpsSettings& s, MPI_Comm comm,
                 int rank) {
  const auto start = std::chrono::steady_clock::now();
  LammpsInstance lmp(kCreateLogFile, comm);
  lmp.file(kCreateInputFile);
  const long long steps = lmp.current_step();
  const double wall = seconds_since(start);
  const double overlap = max_overlap(lmp, s);
  const bool ok = overlap <= kMaxCreationOverlap;
  if (rank == 0) {
    write_json(kCreationRecordFile, {{"max_overlap", overlap},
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
  return ok ? 0 : kWorkerCreationFailed;
}

int approach_stage(const DimensionlessPoint& point, const LammpsSettings& s, MPI_Comm comm,
                   int rank) {
  const auto start = std::chrono::steady_clock::now();
  {
    LammpsInstance lmp(kApproachLogFile, comm);
    lmp.file(kApproachInputFile);
    lmp.flush_log();
  }
  const double wall = seconds_since(start);
  if (rank == 0) {
    const auto [before, after] = approach_volume_fractions();
    const double strain = static_cast<double>(s.approach_steps) * s.shear_rate * s.timestep;
    write_json(kApproachRecordFile, {{"continues_from", point.continues_from},
                                     {"steps", s.approach_steps},
                                     {"strain", strain},
                                     {"phi_before", finite_or_null(before)},
                                     {"phi_after", finite_or_null(after)},
                                     {"wall_seconds", wall}});
    std::printf("approach from %s: %lld steps (strain %.3g), phi %.4f -> %.4f, %.1f s\n",
                point.continues_from.c_str(), static_cast<long long>(s.approach_steps), strain,
                before, after, wall);
    std::fflush(stdout);
  }
  return 0;
}

// input: in.run, or in.resume for a point continued from its restart file; either way the
// chunks decide on the whole series, the parts logged before a kill (run.part<k>.log)
// joined with run.log, as the runner will store it.
int shear_stage(const DimensionlessPoint& point, const LammpsSettings& s, MPI_Comm comm,
                int rank, const char* input) {
  if (const int signal = any_rank_stop_signal(comm)) {  // arrived during the creation
    if (rank == 0) std::printf("interrupted by signal %d before the shear run\n", signal);
    return kWorkerInterrupted;
  }
  LammpsInstance lmp(kRunLogFile, comm);
  lmp.file_stopping_on_signal(input, s.thermo_every);
  if (const int signal = lmp.stopped_by_signal()) return interrupted(lmp, rank, signal);
  const bool controlled = point.control != ControlMode::rate;
  if (controlled) {
    if (const auto exit = record_control(lmp, point, s, rank))
      return *exit == 0 ? finished(lmp, point) : *exit;
  }
  if (!(point.target_error > 0)) return finished(lmp, point);
  const bool resumed = std::strcmp(input, kResumeInputFile) == 0;
  // Under imposed stress the chunks run on past the strain at which in.run's fix halt ends it.
  if (point.control == ControlMode::stress) lmp.command("unfix rheo_halt");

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
      strain = series.samples.empty() ? 0
               : std::isfinite(series.samples.back().strain)
                   ? series.samples.back().strain  // fix rheo/control's count
                   : series.samples.back().step * strain_per_step;
      if (auto unstable = instability_reason(series, s)) {
        reason = "unstable";
        decision = 1;
      } else {
        const auto run =
            analysis::analyse_run(series, run_control(point, s), s.fluid_viscosity,
                                  steady_state_options(point));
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
    if (const int signal = any_rank_stop_signal(comm)) return interrupted(lmp, rank, signal);
    // Under imposed stress, at the rate the controller holds now.
    double rate = s.shear_rate;
    if (point.control == ControlMode::stress) {
      const double held = control_state(lmp).shear_rate;
      if (held > 0) rate = held;
    }
    const long long steps = std::llround(
        std::clamp(next_strain / (rate * s.timestep), 1.0, 2147483647.0));
    // `pre yes` (the default): fix deform derives its tilt schedule and box rate at setup
    // from this run's first and last step. With `pre no` a chunk kept the schedule of the
    // run before: the tilt jumped back to that run's start and swept it again over this
    // chunk's length (seen with xy in the thermo output).
    lmp.command(fmt::format("run {} post no", steps));
    if (const int signal = lmp.stopped_by_signal()) return interrupted(lmp, rank, signal);
    if (controlled) {
      if (const auto exit = record_control(lmp, point, s, rank))
        return *exit == 0 ? finished(lmp, point) : *exit;
    }
    ++chunks;
  }
  if (rank == 0)
    write_json(kStopRecordFile, {{"stop_reason", reason},
                             {"target_error", point.target_error},
                             {"max_strain", max_strain},
                             {"strain", strain},
                             {"chunks", chunks},  // of this attempt
                             {"resumed", resumed},
                             {"relative_error", std::isfinite(rel_error)
                                                    ? nlohmann::json(rel_error)
                                                    : nlohmann::json(nullptr)}});
  return finished(lmp, point);
}


}  // namespace rheo
