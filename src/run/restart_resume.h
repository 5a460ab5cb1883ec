#pragma once
// Continuing a killed shear run from its newest restart file (docs/scaling.md). in.run
// writes restart.<step> every few strain units; a later attempt of the point keeps the
// folder, moves run.log to run.part<k>.log, links the newest complete restart file as
// restart.resume and runs in.resume (`run N upto`). The stored series is the parts joined.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run/log_parser.h"
#include "analysis/stress_series.h"

namespace rheo {

// The step of the newest restart.<step> of dir that is complete: a run log of the folder
// (run.log or a run.part<k>.log) has a thermo row at that step or later (LAMMPS writes
// the restart file before the thermo row of the same step). Empty when there is none.
std::optional<std::int64_t> newest_complete_restart(const std::filesystem::path& dir);

// run.part1.log, run.part2.log, ... of dir, in order.
std::vector<std::filesystem::path> run_log_parts(const std::filesystem::path& dir);

// Prepares dir for a resume from restart.<step>: run.log becomes the next run.part<k>.log,
// restart.resume a copy of restart.<step>; older restart files are removed.
void prepare_resume(const std::filesystem::path& dir, std::int64_t step);

// Removes restart.<step> and restart.resume of dir.
void remove_restart_files(const std::filesystem::path& dir);

// The shear series of a point run in parts: each part's rows up to and including the
// first step of the next part (whose own row there, a setup after read_restart, is
// dropped), then the rest of the last (run.log); step from the first row of part 1 and
// time = step * timestep (LAMMPS's Time restarts after read_restart + timestep). Without
// parts: the series of run.log as it is. Throws like stress_series_from_log.
StressSeries joined_stress_series(const std::filesystem::path& dir, double timestep);
// The same with run.log already parsed (the runner has it: one parse per finished point).
StressSeries joined_stress_series(const std::filesystem::path& dir, double timestep,
                                  const ParsedLog& run_log);

}  // namespace rheo
