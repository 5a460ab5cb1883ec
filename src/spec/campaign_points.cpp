// Expansion of a spec into points (Cartesian product x replicas) and the checks that can
// only be made per point.
#include <fmt/format.h>

#include <cstdint>
#include <limits>

#include "spec/campaign_spec.h"
#include "spec/input_error.h"
#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

constexpr std::int64_t kMaxInt32 = 2147483647;  // LAMMPS: seeds and `run N` are int
// Below 20 particles the box is a few diameters wide: each particle meets its own periodic
// images, and the stress is a box artefact (docs/numerics.md, hard cases).
constexpr std::int64_t kMinParticles = 20;
// Far beyond what one core shears in a useful time; mostly catches a misplaced exponent.
constexpr std::int64_t kMaxParticles = 10000000;

// Calls visit(point, sweep_index) for every point, in the order documented in points().
template <class Visit>
void for_each_point(const CampaignSpec& spec, Visit&& visit) {
  for (const auto& axis : spec.sweep) {
    if (axis.values.empty()) return;  // an empty product; the parser rejects this
  }
  for (int replica = 0; replica < spec.replicas; ++replica) {
    std::vector<std::size_t> index(spec.sweep.size(), 0);
    while (true) {
      DimensionlessPoint point = spec.base;
      for (std::size_t a = 0; a < spec.sweep.size(); ++a) {
        set_parameter(point, spec.sweep[a].key, spec.sweep[a].values[index[a]]);
      }
      point.replica = replica;
      point.seed += kReplicaSeedStride * replica;
      visit(point, index);
      // Odometer: the last axis turns fastest.
      std::size_t a = spec.sweep.size();
      while (a > 0 && ++index[a - 1] == spec.sweep[a - 1].values.size()) {
        index[a - 1] = 0;
        --a;
      }
      if (a == 0) break;
    }
  }
}

// Where in the spec the point's value of `key` came from.
std::string source_field(const CampaignSpec& spec, const std::vector<std::size_t>& index,
                         const std::string& key) {
  for (std::size_t a = 0; a < spec.sweep.size(); ++a) {
    if (spec.sweep[a].key == key) return fmt::format("sweep.{}[{}]", key, index[a]);
  }
  return "base." + key;
}

void validate_point(const CampaignSpec& spec, const DimensionlessPoint& point,
                    const std::vector<std::size_t>& index) {
  const auto field = [&](const char* key) { return source_field(spec, index, key); };
  if (!(point.h_min < point.h_cut)) {
    // Name the swept one of the two, if only one is swept: that is where the bad pair is.
    const bool blame_h_cut = field("h_cut").rfind("sweep.", 0) == 0 &&
                             field("h_min").rfind("base.", 0) == 0;
    throw InputError(field(blame_h_cut ? "h_cut" : "h_min"),
                     fmt::format("{}", blame_h_cut ? point.h_cut : point.h_min),
                     fmt::format("h_min (= {}) must be < h_cut (= {})", point.h_min,
                                 point.h_cut));
  }
  if (point.seed + 1 > kMaxInt32) {
    throw InputError(field("seed"), fmt::format("{}", point.seed - kReplicaSeedStride *
                                                                       point.replica),
                     fmt::format("replica {} would use seeds {} and {}, beyond LAMMPS's "
                                 "limit {}",
                                 point.replica, point.seed, point.seed + 1, kMaxInt32));
  }
  const LammpsSettings settings = map_to_lammps(point);
  const std::int64_t particles = settings.n_large + settings.n_small;
  if (particles < kMinParticles) {
    throw InputError(field("a_over_L"), fmt::format("{}", point.a_over_L),
                     fmt::format("the box holds only {} particles at phi = {} and "
                                 "size_ratio = {}; at least {} are needed, lower a_over_L",
                                 particles, point.phi, point.size_ratio, kMinParticles));
  }
  if (particles > kMaxParticles) {
    throw InputError(field("a_over_L"), fmt::format("{}", point.a_over_L),
                     fmt::format("the box would hold {} particles, more than the limit "
                                 "{}; raise a_over_L",
                                 particles, kMaxParticles));
  }
  if (settings.run_steps < 1) {
    throw InputError(field("strain"), fmt::format("{}", point.strain),
                     fmt::format("the strain is less than one timestep of shear "
                                 "(gamma_dot dt = {})",
                                 settings.shear_rate * settings.timestep));
  }
  if (settings.run_steps > kMaxInt32) {
    throw InputError(field("strain"), fmt::format("{}", point.strain),
                     fmt::format("needs {} steps of dt = {} at shear rate {}, more than "
                                 "LAMMPS's {} per run; lower strain or raise "
                                 "stiffness_number or timestep",
                                 settings.run_steps, settings.timestep,
                                 settings.shear_rate, kMaxInt32));
  }
  if (point.timestep && !point.allow_unstable && settings.timestep > settings.stability_timestep) {
    throw InputError(field("timestep"), fmt::format("{}", *point.timestep),
                     fmt::format("above the stability limit {:.3g} of this point "
                                 "(docs/numerics.md); use \"auto\" ({:.3g}), a timestep "
                                 "<= {:.3g}, or \"allow_unstable\": true",
                                 settings.stability_timestep, [&] {
                                   DimensionlessPoint automatic = point;
                                   automatic.timestep.reset();
                                   return map_to_lammps(automatic).timestep;
                                 }(),
                                 settings.stability_timestep));
  }
  if (point.target_error > 0 && point.max_strain > 0 && point.max_strain < point.strain) {
    throw InputError(field("max_strain"), fmt::format("{}", point.max_strain),
                     fmt::format("must be >= strain (= {}): the run first shears `strain`, "
                                 "then continues up to max_strain",
                                 point.strain));
  }
  if (point.creation_timestep && !point.allow_unstable &&
      settings.create_timestep > settings.create_stability_timestep) {
    throw InputError(field("creation_timestep"), fmt::format("{}", *point.creation_timestep),
                     fmt::format("above the contact stability limit {:.3g} (t_c / 12.5 of the "
                                 "small pair, docs/numerics.md); use \"auto\" or a smaller "
                                 "value, or \"allow_unstable\": true",
                                 settings.create_stability_timestep));
  }
  if (settings.create_steps > kMaxInt32) {
    // Blame the key that was set: an explicit creation_time, else the timestep.
    const bool long_time = point.creation_time.has_value();
    const auto& value = long_time ? point.creation_time : point.creation_timestep;
    throw InputError(field(long_time ? "creation_time" : "creation_timestep"),
                     value ? fmt::format("{}", *value) : "\"auto\"",
                     fmt::format("the creation stage needs {} steps, more than LAMMPS's "
                                 "{} per run",
                                 settings.create_steps, kMaxInt32));
  }
}

}  // namespace

std::size_t CampaignSpec::point_count() const {
  constexpr std::size_t kSaturated = std::numeric_limits<std::size_t>::max();
  std::size_t count = replicas > 0 ? static_cast<std::size_t>(replicas) : 0;
  for (const auto& axis : sweep) {
    const std::size_t n = axis.values.size();
    if (n != 0 && count > kSaturated / n) return kSaturated;
    count *= n;
  }
  return count;
}

std::vector<DimensionlessPoint> CampaignSpec::points() const {
  std::vector<DimensionlessPoint> result;
  result.reserve(point_count() <= kMaxCampaignPoints ? point_count() : 0);
  for_each_point(*this, [&](const DimensionlessPoint& point, const std::vector<std::size_t>&) {
    result.push_back(point);
  });
  return result;
}

void validate_campaign_points(const CampaignSpec& spec) {
  if (spec.point_count() > kMaxCampaignPoints) {
    throw InputError("sweep", fmt::format("{} points", spec.point_count()),
                     fmt::format("a campaign may have at most {} points (sweep lengths "
                                 "times replicas)",
                                 kMaxCampaignPoints));
  }
  for_each_point(spec, [&](const DimensionlessPoint& point,
                           const std::vector<std::size_t>& index) {
    validate_point(spec, point, index);
  });
}

}  // namespace rheo
