#pragma once
// From a finished shear run's stress series to the averages stored for its point: the
// steady-state analysis of src/analysis, its quality flags, and a JSON record of every
// quantity with its standard error.
#include <optional>
#include <string>

#include "run/log_parser.h"
#include "analysis/run_control.h"
#include "analysis/steady_state.h"
#include "analysis/stress_series.h"
#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"
#include "store/results_store.h"

namespace rheo {

// Why a stress series cannot be a physical result (a run that went numerically unstable):
// a non-finite component, or a stress above k_n / a^2 (the contact stress of overlaps as
// deep as a radius), or a shear stress (-P_xy) negative in more than 5 % of the samples
// after the first 10 % (a dissipative suspension takes up work). Empty when fine.
std::optional<std::string> instability_reason(const StressSeries& series,
                                              const LammpsSettings& settings);

// The worker's records in a point folder (creation.json: overlap and cost of the packing;
// stop.json: why the shear run stopped; control.json: fix rheo/control's end state;
// approach.json: a continued point's start from its chain), merged into
// result.analysis_json; an arrested flow adds the quality flag "arrested".
void attach_worker_records(PointResult& result, const std::string& point_dir);

// Contacts of the sheared packing, from the `compute contacts all pair lubricate/bmpoly`
// columns of in.run (sum of overlaps, number of touching pairs) over the second half of
// the shear run: the mean overlap per contact in units of a, and the contact number
// Z = 2 pairs / N. Empty members when the log has no such columns.
// Under friction_model "critical_load" also the fraction of touching pairs that are
// frictional (F_n >= F_CL), from the `compute friction all pair granular/clm` columns.
struct ContactStatistics {
  std::optional<double> mean_overlap_over_a;
  std::optional<double> contact_number;
  std::optional<double> frictional_fraction;
};
ContactStatistics contact_statistics(const ParsedLog& run_log, const LammpsSettings& settings);

// What the point's rheometer held, for the analysis (analysis/run_control.h): the mode, the
// imposed rate (stress: the rate scale sigma/eta_f), the target and the fixed phi.
analysis::RunControl run_control(const DimensionlessPoint& point, const LammpsSettings& settings);

// How the point's steady state is found: after at least 1 strain of a start from rest; a
// continued point (start "continue") starts sheared, so MSER alone places its cut
// (docs/numerics.md, "Warm starts").
analysis::SteadyStateOptions steady_state_options(const DimensionlessPoint& point);

PointResult summarise_run(const StressSeries& series, const DimensionlessPoint& point,
                          const LammpsSettings& settings,
                          const ContactStatistics& contacts = {});

}  // namespace rheo
