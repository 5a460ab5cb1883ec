#pragma once
// A campaign spec (JSON, docs/spec.md): a base point, sweeps whose Cartesian product gives
// the points, and replicas with distinct seeds. Parsing validates everything, including
// the checks that need the LAMMPS mapping, and throws InputError naming the field.
#include <cstddef>
#include <string>
#include <vector>

#include "spec/dimensionless_point.h"
#include "spec/parameter_keys.h"

namespace rheo {

// Seed offset between replicas: replica r uses seed + 1000 r (and + 1 for the second
// particle type), so replicas never share a packing seed.
inline constexpr std::int64_t kReplicaSeedStride = 1000;
// Largest campaign a spec may describe (guards against accidental huge products).
inline constexpr std::size_t kMaxCampaignPoints = 100000;
// Longest campaign name: it becomes a folder name and part of longer file names (a
// convergence ladder adds 30 characters), which must stay below the usual 255.
inline constexpr std::size_t kMaxNameLength = 100;
// Deepest nesting of '[' and '{' a spec may have (it needs 3).
inline constexpr std::size_t kMaxSpecDepth = 32;

struct SweepAxis {
  std::string key;                     // a parameter key (parameter_keys.h)
  std::vector<ParameterValue> values;  // in spec order, non-empty, no duplicates
};

struct CampaignSpec {
  std::string name;  // [A-Za-z0-9_.-]{1,100}, not "." or ".."; used as a folder name
  std::string description;  // free text, never rendered into LAMMPS inputs
  int replicas = 1;
  DimensionlessPoint base;  // defaults + base values; swept keys are overridden per point
  std::vector<SweepAxis> sweep;  // in spec order
  // The swept key along which points with start "continue" form chains (docs/spec.md,
  // "Warm starts"): "phi" unless the spec's top-level "chain" names another.
  std::string chain = "phi";

  // Number of points: product of sweep lengths times replicas.
  std::size_t point_count() const;
  // Replica-major: all points of replica 0, then replica 1, ... Within a replica, the
  // Cartesian product over sweep axes with the first axis varying slowest (nested loops in
  // spec order). Replica r has seed = point seed + 1000 r and replica = r. A point with
  // start "continue" continues from the point before it in the chain key's sweep list
  // (equal in every other key): continues_from is that point's hash, chain_phi the phi of
  // the first point of its chain; the first one has neither and creates its packing.
  std::vector<DimensionlessPoint> points() const;
};

// Parses and validates spec text. Errors: InputError with field paths like "base.mu",
// "sweep.phi[2]", "replicas", or "spec" (malformed JSON, value "line L, column C").
CampaignSpec parse_campaign_spec(const std::string& text);
// The same, naming `source` (the file) in the messages about malformed JSON.
CampaignSpec parse_campaign_spec(const std::string& text, const std::string& source);

// Reads (read_spec_file, spec_file.h) and parses a spec file; a missing, unreadable,
// special or oversized file is InputError("spec", path).
CampaignSpec load_campaign_spec(const std::string& path);

// The per-point checks (need the combination of values and the LAMMPS mapping): h_min <
// h_cut, seeds within 32 bits, at least 10 particles, step counts LAMMPS accepts. The
// error names the spec entry that set the offending value. parse_campaign_spec calls it.
void validate_campaign_points(const CampaignSpec& spec);

}  // namespace rheo
