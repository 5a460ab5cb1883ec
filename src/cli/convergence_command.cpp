// `rheo-campaign convergence SPEC --point INDEX|HASH [--plot FILE] [--db PATH]
//                           [--tolerance T] [--jobs N]`
//
// For one point of SPEC: a ladder of numerical settings, one factor at a time (timestep,
// stiffness number, Stokes number, particle number); each factor's finest rung is the
// reference of that factor. All of it runs through the normal runner into a database
// (campaigns "<name>-conv-<hash>-<axis>"), so a second call reuses the done runs. Reports
// per setting: eta_r, its error against the reference with the combined statistical error,
// and the wall time per strain unit; marks the Pareto front of (cost, |error|) and
// recommends the cheapest setting within the tolerance. docs/numerics.md.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/convergence_report.h"
#include "analysis/gnuplot_figure.h"
#include "cli/commands.h"
#include "cli/option_checks.h"
#include "cli/output_file.h"
#include "cli/stop_report.h"
#include "run/campaign_runner.h"
#include "run/file_text.h"
#include "run/worker_process.h"
#include "spec/auto_timestep.h"
#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "store/db_path.h"
#include "store/query_result.h"
#include "store/read_only_query.h"

namespace fs = std::filesystem;

namespace rheo::cli {
namespace {

struct Rung {
  Rung(std::string axis_, std::string label_, DimensionlessPoint point_)
      : axis(std::move(axis_)), label(std::move(label_)), point(point_) {}
  std::string axis;   // "base", "timestep", "stiffness_number", "stokes_number", "N"
  std::string label;  // e.g. "dt = 0.0227 m/X_A"
  DimensionlessPoint point;
  std::string hash;
  // From the database, then judged by assess_convergence (error, reference, pareto).
  analysis::ConvergenceRow result;
};

// Lubrication relaxation time m_eff/X_A(h_min) of the point (the timestep unit).
double lubrication_time(const DimensionlessPoint& p) {
  const LammpsSettings s = map_to_lammps(p);
  TimestepScales scales;
  scales.radius_large = s.radius_large;
  scales.fluid_viscosity = s.fluid_viscosity;
  scales.h_min = s.h_min;
  return time_scales(scales).lubrication;
}

double round3(double x) { return std::stod(fmt::format("{:.3g}", x)); }

std::vector<Rung> ladder(const DimensionlessPoint& base) {
  std::vector<Rung> rungs;
  DimensionlessPoint b = base;
  b.replica = 0;
  b.target_error = 0;
  b.max_strain = 0;
  b.dump_every = 0;
  rungs.push_back({"base", "the point as given", b});
  // Timestep: fractions of m_eff/X_A below the automatic 0.2, down to the seed's 1e-4
  // scaled by it (0.0227).
  const double tau = lubrication_time(b);
  for (double c : {0.1, 0.0227}) {
    Rung r{"timestep", fmt::format("dt = {:g} m/X_A", c), b};
    r.point.timestep = round3(c * tau);
    rungs.push_back(r);
  }
  // Stiffness and Stokes numbers: a factor 3 below (stiffer, less inertia) each, same
  // strain, so about 3x the steps.
  {
    Rung r{"stiffness_number", fmt::format("stiffness {:g}", b.stiffness_number / 3), b};
    r.point.stiffness_number = b.stiffness_number / 3;
    rungs.push_back(r);
  }
  {
    Rung r{"stokes_number", fmt::format("Stokes {:g}", b.stokes_number / 3), b};
    r.point.stokes_number = b.stokes_number / 3;
    rungs.push_back(r);
  }
  {  // N from ~200 up: twice the particles.
    Rung r{"N", "2 x N", b};
    r.point.a_over_L = b.a_over_L / std::cbrt(2.0);
    rungs.push_back(r);
  }
  for (auto& r : rungs) {
    // Explicit timesteps below the limit need no allow_unstable: drop it when not needed.
    if (r.point.timestep && *r.point.timestep <= map_to_lammps(r.point).stability_timestep)
      r.point.allow_unstable = false;
    r.hash = point_hash(r.point);
  }
  return rungs;
}

}  // namespace

int convergence_command(const ConvergenceArgs& args) {
  const CampaignSpec spec = load_campaign_spec(args.spec_path);
  const auto points = spec.points();
  const DimensionlessPoint* chosen = nullptr;
  if (!args.point.empty() &&
      std::all_of(args.point.begin(), args.point.end(), [](char c) { return std::isdigit(c); }) &&
      args.point.size() < 16) {
    const std::size_t index = std::stoul(args.point);
    if (index < points.size()) chosen = &points[index];
  }
  for (const auto& p : points) {
    if (!chosen && point_hash(p) == args.point) chosen = &p;
  }
  if (!chosen)
    throw InputError("--point", args.point,
                     fmt::format("not an index 0..{} or a point hash of {}", points.size() - 1,
                                 args.spec_path));
  // A rung is a one-point campaign: it has no neighbour to continue from.
  if (chosen->start == StartMode::continued)
    throw InputError("--point", args.point,
                     "is a warm start (start \"continue\"): a ladder's rungs are one-point "
                     "campaigns with no neighbour to continue from; check the numerics on "
                     "the same point with start \"fresh\"");
  check_writable_db_path(args.db_path);
  if (!args.plot.empty()) check_output_file("--plot", args.plot);
  const int jobs = bounded_jobs(args.jobs, 1, "--jobs");

  std::vector<Rung> rungs = ladder(*chosen);
  // The rungs' names must pass the spec's name rule too: "-conv-", 16 hex digits, "-k".
  const std::string stem = fmt::format(
      "{}-conv-{}", spec.name.substr(0, kMaxNameLength - 24), rungs.front().hash);

  // One single-point campaign per rung: the ladder is not a Cartesian product.
  const fs::path spec_dir = fs::path(work_root_for(args.db_path)) / "convergence-specs";
  fs::create_directories(spec_dir);
  std::size_t failed = 0;
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    nlohmann::ordered_json j;
    j["name"] = fmt::format("{}-{}", stem, k);
    j["description"] = fmt::format("convergence ladder of {}: {}", rungs.front().hash,
                                   rungs[k].label);
    j["base"] = point_to_spec_base(rungs[k].point);
    const fs::path file = spec_dir / (j["name"].get<std::string>() + ".json");
    write_file_text(file, j.dump(2) + "\n");
    const CampaignSpec rung_spec = load_campaign_spec(file.string());
    CampaignRunOptions options;
    options.db_path = args.db_path;
    options.template_dir = template_dir();
    options.worker_executable = lammps_executable_path();
    options.jobs = jobs;
    options.show_progress = !args.quiet;
    const auto summary = run_campaign(rung_spec, j.dump(2), options);
    failed += summary.failed;
    if (summary.stop_signal != 0) return report_stop(summary);
  }

  for (auto& rung : rungs) {
    analysis::ConvergenceRow& r = rung.result;
    r.axis = rung.axis;
    const auto q = run_read_only_query(
        args.db_path,
        fmt::format("SELECT r.eta_r, r.eta_r_err, r.wall_seconds, r.strain, r.status, "
                    "json_extract(p.analysis_json, '$.creation.wall_seconds') "
                    "FROM results r LEFT JOIN point_results p ON p.run_id = r.run_id "
                    "WHERE r.point_hash = '{}' LIMIT 1",
                    rung.hash));
    if (q.rows.empty()) continue;
    const auto& row = q.rows.front();
    r.done = std::holds_alternative<std::string>(row[4]) &&
             std::get<std::string>(row[4]) == "done";
    r.eta_r = number_value(row[0]);
    r.eta_r_err = number_value(row[1]);
    // Cost of the shear run alone: the creation stage is the same for every rung that
    // shares a packing, and would dominate a short ladder.
    const double creation = number_value(row[5]);
    r.cost = (number_value(row[2]) - (std::isfinite(creation) ? creation : 0.0)) /
             number_value(row[3]);
  }
  // Errors against each axis's finest rung, Pareto front, recommendation: pure, in
  // analysis/convergence_report.h.
  std::vector<analysis::ConvergenceRow> rows;
  for (const auto& r : rungs) rows.push_back(r.result);
  const analysis::ConvergenceReport report = analysis::assess_convergence(rows, args.tolerance);
  for (std::size_t k = 0; k < rungs.size(); ++k) rungs[k].result = report.rows[k];
  auto is_reference = [](const Rung& r) { return r.result.reference; };
  const Rung* best = report.recommended >= 0 ? &rungs[report.recommended] : nullptr;
  fmt::print("\nconvergence of point {} (phi = {:g}, mu = {:g}); each axis against its "
             "finest rung (marked ref); the base row shows its largest error\n",
             rungs.front().hash, chosen->phi, chosen->mu);
  fmt::print("{:<18} {:<26} {:>10} {:>9} {:>9} {:>9} {:>11} {}\n", "axis", "setting",
             "dt", "eta_r", "+-", "error", "+-", "s/strain");
  for (const auto& r : rungs) {
    const double dt = map_to_lammps(r.point).timestep;
    fmt::print("{:<18} {:<26} {:>10.3g} {:>9.4g} {:>9.2g} {:>+9.3f} {:>11.3f} {:.1f}{}{}\n",
               r.axis, r.label, dt, r.result.eta_r, r.result.eta_r_err, r.result.error, r.result.error_err, r.result.cost,
               r.result.pareto ? "  pareto" : (is_reference(r) ? "  ref" : ""),
               &r == best ? "  <- recommended" : "");
  }
  for (const auto& e : report.base_errors)
    fmt::print("  base against the finest {}: {:+.3f} +- {:.3f}\n", e.axis, e.error,
               e.error_err);
  if (best)
    fmt::print("recommended: {} ({}), |error| {:.3f} <= tolerance {:.3f} or 2 sigma, "
               "{:.1f} s per strain unit\n",
               best->label, best->hash, std::abs(best->result.error), args.tolerance, best->result.cost);
  else
    fmt::print("no setting is within the tolerance {:.3f} of the reference\n", args.tolerance);

  if (!args.plot.empty()) {
    analysis::GnuplotFigure figure(args.plot);
    std::string all, front, rec;
    std::vector<std::pair<double, double>> front_points;  // drawn as a line: by cost
    for (const auto& r : rungs) {
      if (is_reference(r) || !std::isfinite(r.result.error)) continue;
      const double e = std::max(std::abs(r.result.error), 1e-4);
      all += fmt::format("{} {} {} \"{}\"\n", r.result.cost, e, r.result.error_err, r.label);
      if (r.result.pareto) front_points.emplace_back(r.result.cost, e);
      if (&r == best) rec += fmt::format("{} {}\n", r.result.cost, e);
    }
    std::sort(front_points.begin(), front_points.end());
    for (const auto& [x, y] : front_points) front += fmt::format("{} {}\n", x, y);
    if (all.empty()) all = "1 1 0 \"none\"\n";
    if (front.empty()) front = "1 1\n";
    if (rec.empty()) rec = "1 1\n";
    const std::string d_all = figure.data("all.dat", all);
    const std::string d_front = figure.data("front.dat", front);
    const std::string d_rec = figure.data("rec.dat", rec);
    figure.render(fmt::format(
        "set logscale xy\nset xlabel 'wall seconds per strain unit (shear run)'\n"
        "set ylabel '|eta_r - eta_r,ref| / eta_r,ref'\nset key top right\n"
        "set title {}\n"
        "plot {} using 1:2:3 with yerrorbars pt 7 title 'settings (error bar: combined "
        "statistical)', '' using 1:2:4 with labels offset 1,1 font ',9' notitle, "
        "{} using 1:2 with lines lw 2 title 'Pareto front', "
        "{} using 1:2 with points pt 6 ps 3 lw 2 title 'recommended', "
        "{} with lines dt 2 title 'tolerance'\n",
        analysis::gnuplot_quote(fmt::format("convergence of {} (phi = {:g})",
                                            rungs.front().hash, chosen->phi)),
        d_all, d_front, d_rec, args.tolerance));
    fmt::print("plot written to {}\n", args.plot);
  }
  return failed > 0 ? 1 : 0;
}

}  // namespace rheo::cli
