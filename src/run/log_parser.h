#pragma once
// Reads the text of a LAMMPS log (or screen output) into its thermo blocks, warnings and
// error, and extracts the stress series of the shear run. Pure functions: no I/O.
//
// Format (LAMMPS 29 Sep 2021): each `run` prints a header line of thermo keywords, rows of
// numbers, and closes with "Loop time of T on P procs for S steps with N atoms". WARNING
// lines can appear anywhere, also between rows; an error prints "ERROR: ..." and then
// "Last command: ..." and the process ends. `thermo_modify line multi/yaml` is not read.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/stress_series.h"

namespace rheo {

// "Loop time of 0.0826358 on 1 procs for 3000 steps with 200 atoms"
struct LoopSummary {
  double seconds = 0;
  int procs = 0;
  std::int64_t steps = 0;
  std::int64_t atoms = 0;
};

struct ThermoBlock {
  std::vector<std::string> columns;        // as printed: "Step", "Time", "c_str[1]", ...
  std::vector<std::vector<double>> rows;   // each row has columns.size() values
  std::optional<LoopSummary> loop;         // empty: the run did not finish

  bool complete() const { return loop.has_value(); }
  // Index of a column; "Step" and "Time" match case-insensitively like thermo keywords.
  std::optional<std::size_t> column_index(std::string_view name) const;
};

struct LogWarning {
  std::string text;                  // the whole line, "WARNING: ..."
  std::optional<std::size_t> block;  // index of the thermo block it interrupted, if any
  std::size_t rows_before = 0;       // rows of that block printed before the warning
};

struct LogError {
  std::string text;          // the whole line, "ERROR: Lost atoms: ... (src/thermo.cpp:439)"
  std::string last_command;  // after "Last command: ", empty when absent
};

struct ParsedLog {
  std::string version_line;  // "LAMMPS (29 Sep 2021 - Update 2)", empty if absent
  std::vector<ThermoBlock> blocks;
  std::vector<LogWarning> warnings;
  std::optional<LogError> error;  // the first ERROR line
  // The last block has no Loop line and no ERROR explains it: the process was killed
  // (or is still running).
  bool truncated = false;
  bool finished = false;  // "Total wall time: ..." was printed (clean exit)
};

// Never throws on odd text: lines that are neither header, row, warning nor error are
// skipped. A row with the wrong number of values or an unparsable token is skipped, and so
// is a last line without its newline (LAMMPS writes whole lines; a cut one is partial).
ParsedLog parse_lammps_log(std::string_view text);

struct StressLogOptions {
  std::string compute_id = "str";   // `compute <id> all pressure NULL pair`: c_<id>[1..6]
  // For a thermo style without a Step column (the seed's): step = round(time / timestep).
  std::optional<double> timestep;
};

// The stress series of the LAST block that has the columns Time and c_<id>[1..6] (the
// shear run; earlier blocks are the packing stage). Step and time are counted from the
// block's first row, which LAMMPS prints at the start of the run. Blocks just before it
// with the same columns whose last Step is its first (a run continued in chunks) are
// joined to it, the repeated row once. Throws
// std::runtime_error when no block has those columns, or when Step is missing and no
// timestep is given.
StressSeries stress_series_from_log(const ParsedLog& log, const StressLogOptions& options = {});

}  // namespace rheo
