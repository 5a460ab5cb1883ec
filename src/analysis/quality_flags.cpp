#include "analysis/quality_flags.h"

#include <cmath>
#include <stdexcept>

namespace rheo::analysis {
namespace {

constexpr QualityFlag kAllFlags[] = {QualityFlag::kNoPlateau, QualityFlag::kErrorUncertain,
                                     QualityFlag::kSoftContacts, QualityFlag::kInertia,
                                     QualityFlag::kFewParticles, QualityFlag::kArrested,
                                     QualityFlag::kHistoryDependent};

bool above(double value, double threshold) { return std::isfinite(value) && value > threshold; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

QualityFlags quality_flags(const SteadyStateEstimate& steady_state,
                           std::optional<double> mean_overlap_over_a, double stokes_number,
                           double a_over_L, const QualityThresholds& t) {
  QualityFlags flags;
  if (steady_state.no_plateau) flags.insert(QualityFlag::kNoPlateau);
  if (steady_state.error_uncertain) flags.insert(QualityFlag::kErrorUncertain);
  if (mean_overlap_over_a && above(*mean_overlap_over_a, t.max_overlap_over_a))
    flags.insert(QualityFlag::kSoftContacts);
  if (above(stokes_number, t.max_stokes_number)) flags.insert(QualityFlag::kInertia);
  if (above(a_over_L, t.max_a_over_L)) flags.insert(QualityFlag::kFewParticles);
  return flags;
}

bool excludes_from_fits(QualityFlag flag) { return flag != QualityFlag::kErrorUncertain; }

QualityFlags fit_exclusion_flags(const QualityFlags& flags) {
  QualityFlags out;
  for (QualityFlag f : flags)
    if (excludes_from_fits(f)) out.insert(f);
  return out;
}

std::string to_string(QualityFlag flag) {
  switch (flag) {
    case QualityFlag::kNoPlateau: return "no_plateau";
    case QualityFlag::kErrorUncertain: return "error_uncertain";
    case QualityFlag::kSoftContacts: return "soft_contacts";
    case QualityFlag::kInertia: return "inertia";
    case QualityFlag::kFewParticles: return "few_particles";
    case QualityFlag::kArrested: return "arrested";
    case QualityFlag::kHistoryDependent: return "history_dependent";
  }
  return "unknown";
}

std::optional<QualityFlag> parse_quality_flag(std::string_view name) {
  name = trim(name);
  for (QualityFlag f : kAllFlags)
    if (to_string(f) == name) return f;
  return std::nullopt;
}

std::string to_string(const QualityFlags& flags) {
  std::string out;
  for (QualityFlag f : flags) {
    if (!out.empty()) out += ',';
    out += to_string(f);
  }
  return out;
}

QualityFlags parse_quality_flags(std::string_view text) {
  QualityFlags flags;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string_view item = trim(text.substr(0, comma));
    if (!item.empty()) {
      const auto f = parse_quality_flag(item);
      if (!f) throw std::invalid_argument("unknown quality flag '" + std::string(item) + "'");
      flags.insert(*f);
    }
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return flags;
}

}  // namespace rheo::analysis
