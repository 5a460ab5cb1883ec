#pragma once
// The files of a point's folder, <db>.runs/<point hash>/ (docs/scaling.md), in one place:
// the renderer writes the inputs, the worker runs them and writes its records, the runner
// reads the logs and records back. The templates hard-code the logs and the data file.
#include <cstdint>
#include <string>

namespace rheo {

// Inputs, rendered from templates/.
inline constexpr const char* kCreateInputFile = "in.create";
inline constexpr const char* kRunInputFile = "in.run";
// A continued point's first stage (start "continue"): brings state.previous, the final
// state of the point before it in its chain, to this point's phi; writes state.start.
inline constexpr const char* kApproachInputFile = "in.approach";
// Continues a killed or interrupted shear run from restart.resume, the newest complete
// restart.<step> that in.run (or an earlier in.resume) wrote.
inline constexpr const char* kResumeInputFile = "in.resume";

// The point (its canonical JSON; the worker reads it back) and, from `render`, the LAMMPS
// quantities it maps to.
inline constexpr const char* kPointFile = "point.json";
inline constexpr const char* kLammpsSettingsFile = "lammps.json";

// LAMMPS's logs and the packing in.create writes for in.run.
inline constexpr const char* kCreateLogFile = "create.log";
inline constexpr const char* kRunLogFile = "run.log";
inline constexpr const char* kPackingDataFile = "data.file";
// A continued point's approach log (in.approach).
inline constexpr const char* kApproachLogFile = "approach.log";
// run.log of an earlier attempt, kept when a point resumes: run.part1.log, run.part2.log...
inline std::string run_log_part_file(int part) {
  return "run.part" + std::to_string(part) + ".log";
}

// The worker's records: the packing's check, the stopping rule's decision, and its stdout
// and stderr (which the runner quotes when it fails).
inline constexpr const char* kCreationRecordFile = "creation.json";
inline constexpr const char* kStopRecordFile = "stop.json";
// fix rheo/control's state at the end of the shear run: status, rate, phi, strain.
inline constexpr const char* kControlRecordFile = "control.json";
// The approach's record: steps, phi before and after, wall time (continued points).
inline constexpr const char* kApproachRecordFile = "approach.json";
inline constexpr const char* kWorkerOutputFile = "worker.out";

// Restart files: restart.<step> from in.run's `restart N restart.*` or at a stop signal,
// and the copy in.resume reads.
inline std::string restart_file(std::int64_t step) { return "restart." + std::to_string(step); }
inline constexpr const char* kResumeRestartFile = "restart.resume";

// Warm starts (docs/spec.md): the runner copies the final state of the point before in
// the chain (its state.final) into the folder as state.previous; in.approach writes
// state.start for in.run; a continued point's shear run ends by writing state.final.
// Not restart.<step> names: the resume logic neither reads nor removes them.
inline constexpr const char* kPreviousStateFile = "state.previous";
inline constexpr const char* kStartStateFile = "state.start";
inline constexpr const char* kFinalStateFile = "state.final";

}  // namespace rheo
