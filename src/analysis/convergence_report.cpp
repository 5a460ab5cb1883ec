#include "analysis/convergence_report.h"

#include <cmath>
#include <limits>

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void compare(const ConvergenceRow& row, const ConvergenceRow& ref, bool same, double& error,
             double& error_err) {
  error = error_err = kNaN;
  if (!row.done || !ref.done || !(ref.eta_r != 0)) return;
  error = (row.eta_r - ref.eta_r) / ref.eta_r;
  error_err = (same ? row.eta_r_err : std::hypot(row.eta_r_err, ref.eta_r_err)) /
              std::abs(ref.eta_r);
}

}  // namespace

ConvergenceReport assess_convergence(std::vector<ConvergenceRow> rows, double tolerance) {
  ConvergenceReport report;
  std::vector<std::string> axes;
  std::vector<int> reference_of;  // per axis, index of its last row
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    if (rows[k].axis == "base") continue;
    int a = 0;
    while (a < static_cast<int>(axes.size()) && axes[a] != rows[k].axis) ++a;
    if (a == static_cast<int>(axes.size())) {
      axes.push_back(rows[k].axis);
      reference_of.push_back(k);
    }
    reference_of[a] = k;
  }
  for (int ref : reference_of) rows[ref].reference = true;

  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    auto& row = rows[k];
    row.error = row.error_err = kNaN;
    if (row.axis == "base") continue;
    int a = 0;
    while (axes[a] != row.axis) ++a;
    compare(row, rows[reference_of[a]], k == reference_of[a], row.error, row.error_err);
  }
  for (auto& base : rows) {
    if (base.axis != "base") continue;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      AxisError e{axes[a], kNaN, kNaN};
      compare(base, rows[reference_of[a]], false, e.error, e.error_err);
      report.base_errors.push_back(e);
      if (std::isfinite(e.error) && !(std::abs(e.error) <= std::abs(base.error))) {
        base.error = e.error;
        base.error_err = e.error_err;
      }
    }
  }

  auto candidate = [](const ConvergenceRow& r) { return !r.reference && std::isfinite(r.error); };
  for (auto& r : rows) {
    if (!candidate(r)) continue;
    r.pareto = true;
    for (const auto& o : rows) {
      if (&o == &r || !candidate(o)) continue;
      const bool no_worse = o.cost <= r.cost && std::abs(o.error) <= std::abs(r.error);
      const bool better = o.cost < r.cost || std::abs(o.error) < std::abs(r.error);
      if (no_worse && better) r.pareto = false;
    }
  }
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    const auto& r = rows[k];
    if (!candidate(r)) continue;
    const bool ok = std::abs(r.error) <= tolerance || std::abs(r.error) <= 2 * r.error_err;
    if (ok && (report.recommended < 0 || r.cost < rows[report.recommended].cost))
      report.recommended = k;
  }
  report.rows = std::move(rows);
  return report;
}

}  // namespace rheo::analysis
