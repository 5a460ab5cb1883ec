#pragma once
// Shared by test_spec_hardening and test_spec_fuzz: what an accepted spec must give. Every
// point's step counts are within [1, 2^31 - 1] and its rendered in.create and in.run hold
// no `run 0`, no NaN and no infinity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "render/input_renderer.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"

namespace rheo::test {

inline const std::string& template_text(const char* file) {
  static std::map<std::string, std::string> texts;
  auto& text = texts[file];
  if (text.empty()) {
    std::ifstream in(std::string(RHEO_SOURCE_DIR) + "/templates/" + file);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return text;
}

// Empty when the point renders to inputs LAMMPS can run, else what is wrong.
inline std::string render_problem(const DimensionlessPoint& point) {
  constexpr std::int64_t kMaxInt32 = 2147483647;
  const LammpsSettings s = map_to_lammps(point);
  const auto in_range = [&](std::int64_t n) { return n >= 1 && n <= kMaxInt32; };
  if (!in_range(s.run_steps)) return "run_steps " + std::to_string(s.run_steps);
  if (!in_range(s.create_steps)) return "create_steps " + std::to_string(s.create_steps);
  if (!in_range(s.thermo_every)) return "thermo_every " + std::to_string(s.thermo_every);
  if (!in_range(s.create_thermo_every))
    return "create_thermo_every " + std::to_string(s.create_thermo_every);
  const auto values = template_values(s, point);
  for (const auto& [name, text] : values) {
    if (text.find("nan") != std::string::npos || text.find("inf") != std::string::npos)
      return name + " = " + text;
  }
  static const std::regex zero_run(R"((^|\n)run 0\b)");
  for (const char* file : {kCreateInputFile, kRunInputFile}) {
    std::string rendered;
    try {
      rendered = render_template(template_text(file), values);
    } catch (const std::exception& e) {
      return std::string(file) + ": " + e.what();
    }
    if (std::regex_search(rendered, zero_run)) return std::string(file) + ": run 0";
  }
  return "";
}

}  // namespace rheo::test
