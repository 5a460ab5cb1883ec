#include "run/log_parser.h"

#include "render/control_commands.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rheo {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

// A thermo keyword as LAMMPS prints it in the header: Step, E_pair, c_str[1], v_x, f_2[3].
bool is_keyword(std::string_view token) {
  if (token.empty() || !std::isalpha(static_cast<unsigned char>(token[0]))) return false;
  return std::all_of(token.begin(), token.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '[' || c == ']';
  });
}

std::optional<std::vector<std::string>> header_columns(std::string_view line) {
  const auto tokens = split_whitespace(line);
  if (tokens.empty() || !std::all_of(tokens.begin(), tokens.end(), is_keyword)) {
    return std::nullopt;
  }
  return std::vector<std::string>(tokens.begin(), tokens.end());
}

// Whole token as a double (from_chars: locale-free; accepts nan and inf as LAMMPS prints).
std::optional<double> parse_number(std::string_view token) {
  double value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<std::vector<double>> numeric_row(std::string_view line) {
  const auto tokens = split_whitespace(line);
  if (tokens.empty()) return std::nullopt;
  std::vector<double> values;
  values.reserve(tokens.size());
  for (const auto token : tokens) {
    const auto value = parse_number(token);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

std::optional<LoopSummary> loop_summary(std::string_view line) {
  if (!starts_with(line, "Loop time of ")) return std::nullopt;
  const std::string copy(line);
  LoopSummary loop;
  long long steps = 0;
  long long atoms = 0;
  if (std::sscanf(copy.c_str(), "Loop time of %lf on %d procs for %lld steps with %lld atoms",
                  &loop.seconds, &loop.procs, &steps, &atoms) != 4) {
    return std::nullopt;
  }
  loop.steps = steps;
  loop.atoms = atoms;
  return loop;
}

// Line-by-line reader. A header line is only believed once the next row (warnings may come
// in between) has as many numbers as the header has keywords.
class LogReader {
 public:
  void line(std::string_view raw, bool terminated) {
    const std::string_view line = trim(raw);
    if (line.empty()) return;
    if (log_.version_line.empty() && starts_with(line, "LAMMPS (") && line.back() == ')') {
      log_.version_line = std::string(line);
      return;
    }
    if (starts_with(line, "WARNING")) {
      warning(line);
      return;
    }
    if (starts_with(line, "ERROR")) {
      error(line);
      return;
    }
    if (expect_last_command_ && starts_with(line, "Last command:")) {
      log_.error->last_command = std::string(trim(line.substr(13)));
      expect_last_command_ = false;
      return;
    }
    expect_last_command_ = false;
    if (starts_with(line, "Total wall time:")) {
      log_.finished = true;
      return;
    }
    if (const auto loop = loop_summary(line)) {
      pending_header_.reset();
      if (in_block_) log_.blocks.back().loop = *loop;
      in_block_ = false;
      return;
    }
    if (auto values = numeric_row(line)) {
      // A line cut by a kill may still parse (a shortened last number): never trust it.
      if (terminated) row(std::move(*values));
      return;
    }
    pending_header_ = header_columns(line);
  }

  ParsedLog finish() && {
    log_.truncated = !log_.blocks.empty() && !log_.blocks.back().complete() && !log_.error;
    return std::move(log_);
  }

 private:
  void row(std::vector<double>&& values) {
    if (pending_header_ && pending_header_->size() == values.size()) {
      ThermoBlock block;
      block.columns = std::move(*pending_header_);
      log_.blocks.push_back(std::move(block));
      in_block_ = true;
    }
    pending_header_.reset();
    if (!in_block_) return;
    ThermoBlock& block = log_.blocks.back();
    if (values.size() == block.columns.size()) block.rows.push_back(std::move(values));
  }

  void warning(std::string_view line) {
    LogWarning warning{std::string(line), std::nullopt, 0};
    if (in_block_) {
      warning.block = log_.blocks.size() - 1;
      warning.rows_before = log_.blocks.back().rows.size();
    }
    log_.warnings.push_back(std::move(warning));
  }

  void error(std::string_view line) {
    pending_header_.reset();
    in_block_ = false;
    if (log_.error) return;  // other ranks may repeat it; the first one is the cause
    log_.error = LogError{std::string(line), {}};
    expect_last_command_ = true;
  }

  ParsedLog log_;
  bool in_block_ = false;
  bool expect_last_command_ = false;
  std::optional<std::vector<std::string>> pending_header_;
};

}  // namespace

std::optional<std::size_t> ThermoBlock::column_index(std::string_view name) const {
  const bool keyword_like = iequals(name, "Step") || iequals(name, "Time");
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (keyword_like ? iequals(columns[i], name) : columns[i] == name) return i;
  }
  return std::nullopt;
}

ParsedLog parse_lammps_log(std::string_view text) {
  LogReader reader;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      reader.line(text.substr(start), false);
      break;
    }
    reader.line(text.substr(start, end - start), true);
    start = end + 1;
  }
  return std::move(reader).finish();
}

StressSeries stress_series_from_log(const ParsedLog& log, const StressLogOptions& options) {
  std::vector<std::string> stress_names;
  for (int i = 1; i <= 6; ++i) {
    stress_names.push_back("c_" + options.compute_id + "[" + std::to_string(i) + "]");
  }
  for (auto block = log.blocks.rbegin(); block != log.blocks.rend(); ++block) {
    const auto time = block->column_index("Time");
    std::vector<std::size_t> stress;
    for (const auto& name : stress_names) {
      if (const auto index = block->column_index(name)) stress.push_back(*index);
    }
    if (!time || stress.size() != 6) continue;

    const auto step = block->column_index("Step");
    if (!step && !(options.timestep && *options.timestep > 0)) {
      throw std::runtime_error("stress series: the thermo block with " + stress_names[0] +
                               " has no Step column and no timestep was given");
    }
    StressSeries series;
    if (block->rows.empty()) return series;
    // A shear run continued in chunks (`run N post no`, target_error) prints one
    // block per chunk, each starting with the last row of the one before: join them.
    auto start = block;
    while (step && std::next(start) != log.blocks.rend()) {
      const auto& before = *std::next(start);
      if (before.columns != start->columns || before.rows.empty() || start->rows.empty() ||
          before.rows.back()[*step] != start->rows.front()[*step])
        break;
      ++start;
    }
    std::vector<const std::vector<double>*> rows;
    for (auto b = start;; --b) {
      for (std::size_t r = 0; r < b->rows.size(); ++r) {
        if (r == 0 && !rows.empty() && (*rows.back())[*step] == b->rows[0][*step]) continue;
        rows.push_back(&b->rows[r]);
      }
      if (b == block) break;
    }
    const auto& first = *rows.front();
    // fix rheo/control's outputs (render/control_commands.h), when the run has the fix. Its
    // strain counts from the fix's definition before the shear run, through restarts.
    const auto rate = block->column_index(kControlRateColumn);
    const auto phi = block->column_index(kControlPhiColumn);
    const auto strain = block->column_index(kControlStrainColumn);
    for (const auto* row_pointer : rows) {
      const auto& row = *row_pointer;
      StressSample sample;
      sample.time = row[*time] - first[*time];
      sample.step = step ? std::llround(row[*step] - first[*step])
                         : std::llround(sample.time / *options.timestep);
      for (std::size_t k = 0; k < 6; ++k) sample.pressure[k] = row[stress[k]];
      if (rate) sample.shear_rate = row[*rate];
      if (phi) sample.volume_fraction = row[*phi];
      if (strain) sample.strain = row[*strain];
      series.samples.push_back(sample);
    }
    return series;
  }
  throw std::runtime_error("stress series: no thermo block has the columns Time and " +
                           stress_names[0] + " .. " + stress_names[5] + " (" +
                           std::to_string(log.blocks.size()) + " blocks in the log)");
}

}  // namespace rheo
