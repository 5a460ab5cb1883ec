#include "run/restart_resume.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "render/point_folder.h"
#include "run/file_text.h"
#include "run/log_parser.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

// Largest Step of any thermo row in the log.
std::optional<std::int64_t> last_logged_step(const fs::path& log) {
  std::error_code ec;
  if (!fs::exists(log, ec)) return std::nullopt;
  const auto parsed = parse_lammps_log(read_file_text(log));
  std::optional<std::int64_t> last;
  for (const auto& block : parsed.blocks) {
    const auto step = block.column_index("Step");
    if (!step) continue;
    for (const auto& row : block.rows) {
      const auto s = std::llround(row[*step]);
      if (!last || s > *last) last = s;
    }
  }
  return last;
}

// The step of a file named restart.<digits> (a std::regex cost more to build than the
// whole listing; this runs for every finished point).
std::optional<std::int64_t> restart_step(const std::string& file) {
  constexpr std::string_view prefix = "restart.";
  if (file.size() <= prefix.size() || file.compare(0, prefix.size(), prefix) != 0)
    return std::nullopt;
  if (file.size() - prefix.size() > 18) return std::nullopt;  // fits in int64
  std::int64_t step = 0;
  for (std::size_t k = prefix.size(); k < file.size(); ++k) {
    if (file[k] < '0' || file[k] > '9') return std::nullopt;
    step = 10 * step + (file[k] - '0');
  }
  return step;
}

std::vector<std::pair<std::int64_t, fs::path>> restart_files(const fs::path& dir) {
  std::vector<std::pair<std::int64_t, fs::path>> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (const auto step = restart_step(entry.path().filename().string()))
      files.emplace_back(*step, entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The rows of the stress block of one log with absolute step and time.
std::vector<StressSample> absolute_samples(const ParsedLog& parsed) {
  StressSeries series;
  try {
    series = stress_series_from_log(parsed);
  } catch (const std::runtime_error&) {
    return {};  // a part killed before its first thermo block (while reading the restart)
  }
  // stress_series_from_log counts from the first row of the last stress block.
  std::int64_t step0 = 0;
  double time0 = 0;
  for (auto block = parsed.blocks.rbegin(); block != parsed.blocks.rend(); ++block) {
    const auto step = block->column_index("Step");
    const auto time = block->column_index("Time");
    if (!step || !time || block->rows.empty() || !block->column_index("c_str[4]")) continue;
    // The first block of a chain of continued runs (same columns, first row = last row).
    auto first = block;
    while (std::next(first) != parsed.blocks.rend() &&
           std::next(first)->columns == first->columns && !std::next(first)->rows.empty() &&
           std::next(first)->rows.back()[*step] == first->rows.front()[*step])
      ++first;
    step0 = std::llround(first->rows.front()[*step]);
    time0 = first->rows.front()[*time];
    break;
  }
  std::vector<StressSample> samples = series.samples;
  for (auto& s : samples) {
    s.step += step0;
    s.time += time0;
  }
  return samples;
}

}  // namespace

std::vector<fs::path> run_log_parts(const fs::path& dir) {
  std::vector<fs::path> parts;
  for (int k = 1;; ++k) {
    const fs::path part = dir / run_log_part_file(k);
    std::error_code ec;
    if (!fs::exists(part, ec)) break;
    parts.push_back(part);
  }
  return parts;
}

std::optional<std::int64_t> newest_complete_restart(const fs::path& dir) {
  std::optional<std::int64_t> logged;
  auto logs = run_log_parts(dir);
  logs.push_back(dir / kRunLogFile);
  for (const auto& log : logs) {
    const auto last = last_logged_step(log);
    if (last && (!logged || *last > *logged)) logged = last;
  }
  if (!logged) return std::nullopt;
  const auto files = restart_files(dir);
  for (auto f = files.rbegin(); f != files.rend(); ++f)
    if (f->first > 0 && f->first <= *logged) return f->first;
  return std::nullopt;
}

void prepare_resume(const fs::path& dir, std::int64_t step) {
  const auto parts = run_log_parts(dir);
  std::error_code ec;
  if (fs::exists(dir / kRunLogFile, ec))
    fs::rename(dir / kRunLogFile, dir / run_log_part_file(static_cast<int>(parts.size()) + 1));
  const fs::path chosen = dir / restart_file(step);
  fs::copy_file(chosen, dir / kResumeRestartFile, fs::copy_options::overwrite_existing);
  for (const auto& [s, path] : restart_files(dir))
    if (s != step) fs::remove(path, ec);
}

void remove_restart_files(const fs::path& dir) {
  std::error_code ec;
  for (const auto& [step, path] : restart_files(dir)) fs::remove(path, ec);
  fs::remove(dir / kResumeRestartFile, ec);
}

StressSeries joined_stress_series(const fs::path& dir, double timestep) {
  return joined_stress_series(dir, timestep, parse_lammps_log(read_file_text(dir / kRunLogFile)));
}

StressSeries joined_stress_series(const fs::path& dir, double timestep,
                                  const ParsedLog& run_log) {
  const auto parts = run_log_parts(dir);
  if (parts.empty()) return stress_series_from_log(run_log);
  std::vector<std::vector<StressSample>> pieces;
  for (const auto& part : parts) pieces.push_back(absolute_samples(parse_lammps_log(read_file_text(part))));
  pieces.push_back(absolute_samples(run_log));
  std::vector<StressSample> joined;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const bool last = k + 1 == pieces.size();
    // A part that died before its first thermo row contributes nothing.
    std::optional<std::int64_t> next_start;
    for (std::size_t j = k + 1; j < pieces.size() && !next_start; ++j)
      if (!pieces[j].empty()) next_start = pieces[j].front().step;
    // The row at the restart step is the earlier part's: the resumed part's first row is
    // its setup after read_restart, forces recomputed with full-step velocities, which
    // the lubrication stress depends on (measured 5 % off the row of the uninterrupted run).
    for (const auto& s : pieces[k]) {
      if (!last && next_start && s.step > *next_start) continue;
      if (!joined.empty() && s.step <= joined.back().step) continue;
      joined.push_back(s);
    }
  }
  StressSeries series;
  if (joined.empty()) return series;
  const auto step0 = joined.front().step;
  for (auto s : joined) {
    s.step -= step0;
    s.time = static_cast<double>(s.step) * timestep;
    series.samples.push_back(s);
  }
  return series;
}

}  // namespace rheo
