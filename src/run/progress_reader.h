#pragma once
// Progress of a running shear stage: the step of the newest thermo row of its run.log,
// read incrementally. The orchestrator asks every progress interval; re-parsing the whole
// growing log each time made progress cost O(rows²) over a long point, so each reading
// parses only the complete lines appended since the previous one.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rheo {

// The last thermo step in a stream of log lines: a row is a line inside a thermo block
// (after a header line starting with "Step", before "Loop time") whose first field is an
// integer and whose field count is the header's.
class LastThermoStep {
 public:
  void line(std::string_view text);  // one complete line, without its newline
  std::optional<std::int64_t> step() const { return step_; }
  // The newest row's value in the column named `column` (e.g. "f_2[1]", fix rheo/control's
  // rate), empty when its block has no such column or no row yet.
  std::optional<double> value(std::string_view column) const;

 private:
  std::size_t columns_ = 0;  // of the current block's header; 0 outside a block
  std::vector<std::string> header_;   // of the block of the newest row
  std::vector<std::string> pending_;  // of the current block, until its first row
  std::vector<std::string> row_;      // the newest row's fields
  std::optional<std::int64_t> step_;
};

// LastThermoStep over a file that grows: each read() consumes what was appended.
class LogProgress {
 public:
  explicit LogProgress(std::string path) : path_(std::move(path)) {}
  // Empty while the file does not exist (the packing is still being created).
  std::optional<std::int64_t> read();
  std::optional<double> value(std::string_view column) const { return last_.value(column); }

 private:
  std::string path_;
  long offset_ = 0;
  std::string partial_line_;  // the text after the last newline read so far
  bool seen_file_ = false;
  LastThermoStep last_;
};

}  // namespace rheo
