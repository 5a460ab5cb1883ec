#include "analysis/plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "analysis/gnuplot_figure.h"
#include "analysis/stiffness_numbers.h"
#include "analysis/value_format.h"

namespace rheo::analysis {
namespace {

// Colour-blind-safe palette (Okabe-Ito).
constexpr const char* kBlue = "#0072B2";
constexpr const char* kVermillion = "#D55E00";
constexpr const char* kGrey = "#555555";

// Rows kept in the fits with an inflated error (error_uncertain): open squares in the data
// colour, apart from the filled points and from the grey open circles left out of the fit.
constexpr const char* kUncertainTitle = "error uncertain (inflated s.e.)";
bool uncertain(const FlowCurveRow& r) { return r.flags.count(QualityFlag::kErrorUncertain) > 0; }

// Appends one clause to a gnuplot "plot" command, starting it if empty.
void add_clause(std::string& plot, const std::string& clause) {
  plot += (plot.empty() ? "plot " : ", \\\n     ") + clause;
}

// The "plot ..." clauses of a fitted figure's points: those the fit used, those it kept
// with an inflated error (error_uncertain) and those it left out, each set drawn only when
// it has points; `columns` is the using/with part ("using 1:2:3 with yerrorbars").
std::string point_set_clauses(GnuplotFigure& fig, const std::string& used,
                              const std::string& uncertain_points, const std::string& left,
                              const char* columns) {
  std::string plot;
  const auto add = [&plot](const std::string& clause) { add_clause(plot, clause); };
  if (!used.empty())
    add(fig.data("points.dat", used) +
        fmt::format(" {} pt 7 ps 1.5 lw 1.5 lc rgb '{}' title 'simulation (mean ± s.e.)'",
                    columns, kBlue));
  if (!uncertain_points.empty())
    add(fig.data("uncertain.dat", uncertain_points) +
        fmt::format(" {} pt 4 ps 1.5 lw 1.5 lc rgb '{}' title '{}'", columns, kBlue,
                    kUncertainTitle));
  if (!left.empty())
    add(fig.data("left_out.dat", left) +
        fmt::format(" {} pt 6 ps 1.5 lw 1.5 lc rgb '{}' title 'left out of the fit'", columns,
                    kGrey));
  return plot;
}

// Shared look: thick border, outward-free ticks, readable key.
std::string common_style(const PlotOptions& options) {
  std::string s =
      "set border lw 1.5\n"
      "set tics scale 1.5, 0.75\n"
      "set key spacing 1.25 samplen 2.5\n"
      "set bars small\n"
      "set lmargin 11\nset bmargin 4\n";
  if (!options.title.empty()) s += "set title " + gnuplot_quote(options.title) + " noenhanced\n";
  return s;
}

std::string fit_key(const FitResult& fit) {
  std::string key;
  if (fit.model == FitModel::kMaronPierce) {
    key = "{/:Italic A}(1 − {/:Italic φ}/{/:Italic φ}_J)^{−2}";
  } else {
    key = "{/:Italic A}(1 − {/:Italic φ}/{/:Italic φ}_J)^{−{/:Italic β}}, {/:Italic β} = " +
          format_with_error(fit.value("beta"), fit.error("beta"));
  }
  if (fit.dof > 0) key += fmt::format(", χ^2/dof = {:.2f}", fit.chi2_per_dof);
  return key;
}

// gnuplot enhanced text from our own strings: escape the few markup characters.
std::string enhanced_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~')
      out += "\\\\";
    out += c;
  }
  return out;
}

}  // namespace

void plot_viscosity_curve(const std::vector<FlowCurveRow>& rows, const FitResult* fit,
                          const std::filesystem::path& output, const PlotOptions& options) {
  std::set<std::size_t> left_out;
  if (fit)
    for (const ExcludedPoint& e : fit->excluded) left_out.insert(e.index);

  std::string used_data, uncertain_data, left_data;
  double phi_lo = INFINITY, phi_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const FlowCurveRow& r = rows[i];
    const double y = r.quantities.eta_r.mean;
    const double e = std::isfinite(r.quantities.eta_r.std_error) ? r.quantities.eta_r.std_error : 0;
    if (!std::isfinite(r.phi) || !std::isfinite(y) || !(y > 0)) continue;  // not on a log axis
    const std::string line = fmt::format("{:.9g} {:.9g} {:.9g}\n", r.phi, y, e);
    (left_out.count(i) ? left_data : uncertain(r) ? uncertain_data : used_data) += line;
    phi_lo = std::min(phi_lo, r.phi);
    phi_hi = std::max(phi_hi, r.phi);
    y_lo = std::min(y_lo, y - e > 0 ? y - e : y / 2);
    y_hi = std::max(y_hi, y + e);
  }
  if (used_data.empty() && uncertain_data.empty() && left_data.empty())
    throw std::invalid_argument("no point with a positive, finite eta_r to plot");

  const bool with_fit = fit && fit->converged;
  const double phi_j = with_fit ? fit->value("phi_J") : NAN;
  if (with_fit) phi_hi = std::max(phi_hi, phi_j);
  const double x_pad = std::max(0.01, 0.06 * (phi_hi - phi_lo));
  const double x_min = phi_lo - x_pad, x_max = phi_hi + x_pad;

  GnuplotFigure fig(output, options.sources_dir);
  std::string plot =
      point_set_clauses(fig, used_data, uncertain_data, left_data,
                        "using 1:2:3 with yerrorbars");
  const auto add = [&plot](const std::string& clause) { add_clause(plot, clause); };
  std::string extra;
  if (with_fit) {
    // Points crowd towards phi_J, where the curve turns up: space them in log(phi_J - phi).
    std::string curve;
    const double span = phi_j - x_min;
    for (int k = 0; k <= 400; ++k) {
      const double phi = phi_j - span * std::pow(1e-6, k / 400.0);
      curve += fmt::format("{:.9g} {:.9g}\n", phi, evaluate_fit(*fit, phi));
    }
    add(fig.data("fit.dat", curve) +
        fmt::format(" using 1:2 with lines lw 2.5 lc rgb '{}' title \"{}\"", kVermillion,
                    fit_key(*fit)));
    add(fmt::format("keyentry with lines dt 2 lw 2 lc rgb '{}' title \"{{/:Italic φ}}_J = {}\"",
                    kGrey, format_with_error(phi_j, fit->error("phi_J"))));
    extra = fmt::format("set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 2 lw 2 "
                        "lc rgb '{1}' back\n", phi_j, kGrey);
  }

  std::string body = common_style(options);
  body += "set xlabel '{/:Italic φ}'\n"
          "set ylabel '{/:Italic η}_r' offset 0,0\n"
          "set logscale y\nset format y '10^{%L}'\nset mytics 10\n"
          "set key bottom left Left reverse\n";
  // The curve leaves through the top next to phi_J, so the key goes in a decade of headroom
  // below the data, where neither points nor curve can reach it.
  body += fmt::format("set xrange [{:.9g}:{:.9g}]\nset yrange [{:.9g}:{:.9g}]\n", x_min, x_max,
                      y_lo / 10.0, y_hi * 3.0);
  body += extra + plot + "\n";
  fig.render(body);
}

void plot_friction_law(const std::vector<FlowCurveRow>& rows, const BoyerFit* fit,
                       const std::filesystem::path& output, const PlotOptions& options) {
  std::set<std::size_t> left_out;
  if (fit)
    for (const ExcludedPoint& e : fit->friction.excluded) left_out.insert(e.index);
  std::string used_data, uncertain_data, left_data;
  double j_lo = INFINITY, j_hi = -INFINITY;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RheologyQuantities& q = rows[i].quantities;
    const MeanWithError& jv = options.normal_stress_yy ? q.viscous_number_yy : q.viscous_number;
    const MeanWithError& muv = options.normal_stress_yy ? q.mu_yy : q.mu_m;
    const double j = jv.mean, mu = muv.mean;
    if (!std::isfinite(j) || !(j > 0) || !std::isfinite(mu)) continue;
    const auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
    // xyerrorbars on a log axis: keep the lower J bar positive.
    const double je = std::min(finite_or_zero(jv.std_error), 0.999 * j);
    const std::string line = fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", j, mu, je,
                                         finite_or_zero(muv.std_error));
    (left_out.count(i) ? left_data : uncertain(rows[i]) ? uncertain_data : used_data) += line;
    j_lo = std::min(j_lo, j);
    j_hi = std::max(j_hi, j);
  }
  if (used_data.empty() && uncertain_data.empty() && left_data.empty())
    throw std::invalid_argument("no point with a positive, finite J to plot");
  const double x_min = j_lo / 2.5, x_max = j_hi * 2.5;

  GnuplotFigure fig(output, options.sources_dir);
  std::string plot =
      point_set_clauses(fig, used_data, uncertain_data, left_data,
                        "using 1:2:3:4 with xyerrorbars");
  const auto add = [&plot](const std::string& clause) { add_clause(plot, clause); };
  std::string label;
  if (fit && fit->friction.converged) {
    const FitResult& f = fit->friction;
    std::string curve;
    for (int k = 0; k <= 300; ++k) {
      const double j = x_min * std::pow(x_max / x_min, k / 300.0);
      curve += fmt::format("{:.9g} {:.9g}\n", j, evaluate_fit(f, j));
    }
    add(fig.data("fit.dat", curve) +
        fmt::format(" using 1:2 with lines lw 2.5 lc rgb '{}' "
                    "title 'Boyer, Guazzelli \\& Pouliquen (2011)'", kVermillion));
    label = fmt::format(
        "set label 1 \"{{/:Italic μ}}_1 = {}\\n{{/:Italic μ}}_2 = {}\\n{{/:Italic J}}_0 = {}\\n"
        "{{/:Italic φ}}_m = {}{}\" at graph 0.96, graph 0.30 right front\n",
        format_with_error(f.value("mu1"), f.error("mu1")),
        format_with_error(f.value("mu2"), f.error("mu2")),
        format_with_error(f.value("J0"), f.error("J0")),
        format_with_error(f.value("phi_m"), f.error("phi_m")),
        f.dof > 0 ? fmt::format("\\nχ^2/dof = {:.2f}", f.chi2_per_dof) : std::string());
  }

  std::string body = common_style(options);
  if (options.normal_stress_yy) {
    body += "set xlabel '{/:Italic J} = {/:Italic η}_f{/:Italic γ̇}/{/:Italic P}_{yy}'\n"
            "set ylabel '{/:Italic μ} = {/:Italic σ}_{xy}/{/:Italic P}_{yy}' offset 1,0\n";
  } else {
    body += "set xlabel '{/:Italic J} = {/:Italic η}_f{/:Italic γ̇}/{/:Italic P}'\n"
            "set ylabel '{/:Italic μ}_m = {/:Italic σ}_{xy}/{/:Italic P}' offset 1,0\n";
  }
  body += "set logscale x\nset format x '10^{%L}'\nset mxtics 10\n"
          "set key top left Left reverse\n";
  body += fmt::format("set xrange [{:.9g}:{:.9g}]\n", x_min, x_max);
  body += label + plot + "\n";
  fig.render(body);
}

void plot_volume_fraction_law(const std::vector<FlowCurveRow>& rows, const FitResult* fit,
                              const std::filesystem::path& output, const PlotOptions& options) {
  std::set<std::size_t> left_out;
  if (fit)
    for (const ExcludedPoint& e : fit->excluded) left_out.insert(e.index);
  std::string used_data, uncertain_data, left_data;
  double j_lo = INFINITY, j_hi = -INFINITY;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double j = rows[i].target;
    const MeanWithError& phi = rows[i].quantities.volume_fraction;
    if (!std::isfinite(j) || !(j > 0) || !std::isfinite(phi.mean)) continue;
    const double e = std::isfinite(phi.std_error) ? phi.std_error : 0;
    const std::string line = fmt::format("{:.9g} {:.9g} {:.9g}\n", j, phi.mean, e);
    (left_out.count(i) ? left_data : uncertain(rows[i]) ? uncertain_data : used_data) += line;
    j_lo = std::min(j_lo, j);
    j_hi = std::max(j_hi, j);
  }
  if (used_data.empty() && uncertain_data.empty() && left_data.empty())
    throw std::invalid_argument("no point with a positive imposed J and a finite phi to plot");
  const double x_min = j_lo / 2.5, x_max = j_hi * 2.5;

  GnuplotFigure fig(output, options.sources_dir);
  std::string plot =
      point_set_clauses(fig, used_data, uncertain_data, left_data,
                        "using 1:2:3 with yerrorbars");
  const auto add = [&plot](const std::string& clause) { add_clause(plot, clause); };
  if (fit && fit->converged) {
    std::string curve;
    for (int k = 0; k <= 300; ++k) {
      const double j = x_min * std::pow(x_max / x_min, k / 300.0);
      curve += fmt::format("{:.9g} {:.9g}\n", j, evaluate_fit(*fit, j));
    }
    std::string key = "{/:Italic φ}_m/(1 + {/:Italic J}^{1/2}), {/:Italic φ}_m = " +
                      format_with_error(fit->value("phi_m"), fit->error("phi_m"));
    if (fit->dof > 0) key += fmt::format(", χ^2/dof = {:.2f}", fit->chi2_per_dof);
    add(fig.data("fit.dat", curve) +
        fmt::format(" using 1:2 with lines lw 2.5 lc rgb '{}' title \"{}\"", kVermillion, key));
  }
  std::string body = common_style(options);
  body += "set xlabel 'imposed {/:Italic J} = {/:Italic η}_f{/:Italic γ̇}/{/:Italic P}_{yy}'\n"
          "set ylabel '{/:Italic φ}' offset 1,0\n"
          "set logscale x\nset format x '10^{%L}'\nset mxtics 10\n"
          "set key bottom left Left reverse\nset offsets 0, 0, graph 0.1, graph 0.25\n";
  body += fmt::format("set xrange [{:.9g}:{:.9g}]\n", x_min, x_max);
  body += plot + "\n";
  fig.render(body);
}

void plot_stress_flow_curve(const std::vector<FlowCurveRow>& rows, StressCurveAxis axis,
                            const std::filesystem::path& output, const PlotOptions& options) {
  // One series per phi, in the order of the rows (sorted by phi).
  std::vector<std::pair<double, std::string>> series;
  for (const FlowCurveRow& r : rows) {
    const MeanWithError x = axis == StressCurveAxis::kStress ? measured_stress_stiffness_number(r)
                                                             : measured_stiffness_number(r);
    const MeanWithError& y = r.quantities.eta_r;
    if (!std::isfinite(x.mean) || !(x.mean > 0) || !std::isfinite(y.mean) || !(y.mean > 0))
      continue;  // not on a log axis
    const auto bar = [](const MeanWithError& v) {  // keep the lower bar positive
      return std::min(std::isfinite(v.std_error) ? v.std_error : 0.0, 0.999 * v.mean);
    };
    if (series.empty() || series.back().first != r.phi) series.push_back({r.phi, ""});
    series.back().second +=
        fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", x.mean, y.mean, bar(x), bar(y));
  }
  if (series.empty())
    throw std::invalid_argument("no point with a positive, finite eta_r and " +
                                std::string(axis == StressCurveAxis::kStress ? "stress"
                                                                             : "shear rate") +
                                " to plot");
  constexpr const char* kColours[] = {kBlue, kVermillion, "#009E73", "#CC79A7", "#E69F00",
                                      "#56B4E9"};
  constexpr int kPoints[] = {7, 5, 9, 11, 13, 15};
  GnuplotFigure fig(output, options.sources_dir);
  std::string plot;
  for (std::size_t k = 0; k < series.size(); ++k) {
    add_clause(plot,
               fig.data(fmt::format("phi{}.dat", k), series[k].second) +
                   fmt::format(" using 1:2:3:4 with xyerrorbars pt {} ps 1.5 lw 1.5 lc rgb '{}' "
                               "title '{{/:Italic φ}} = {:.4g}', \\\n     '' using 1:2 with "
                               "lines lw 1 dt 3 lc rgb '{}' notitle",
                               kPoints[k % 6], kColours[k % 6], series[k].first,
                               kColours[k % 6]));
  }
  std::string body = common_style(options);
  if (axis == StressCurveAxis::kStress) {
    body += "set xlabel 'Sk_{/:Italic σ} = ({/:Italic σ}_{xy}/{/:Italic η}_f)"
            "({/:Italic ρa}^3/{/:Italic k}_n)^{1/2}'\n";
  } else {
    body += "set xlabel 'Sk = {/:Italic γ̇}({/:Italic ρa}^3/{/:Italic k}_n)^{1/2}'\n";
  }
  body += "set ylabel '{/:Italic η}_r = {/:Italic σ}_{xy}/{/:Italic η}_f{/:Italic γ̇}' "
          "offset 1,0\n"
          "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
          "set mxtics 10\nset mytics 10\nset key top right\n"
          "set offsets graph 0.1, graph 0.1, graph 0.2, graph 0.1\n";
  body += plot + "\n";
  fig.render(body);
}

void plot_strain_series(const std::vector<double>& strain, const std::vector<double>& eta_r,
                        const SteadyStateEstimate& ss, const std::filesystem::path& output,
                        const PlotOptions& options) {
  if (strain.size() != eta_r.size() || strain.empty())
    throw std::invalid_argument("strain series: strain and eta_r empty or of unequal length");
  std::string raw;
  raw.reserve(strain.size() * 24);
  double retained_hi = -INFINITY, retained_lo = INFINITY, all_hi = -INFINITY;
  for (std::size_t i = 0; i < strain.size(); ++i) {
    if (!std::isfinite(strain[i]) || !std::isfinite(eta_r[i])) continue;
    raw += fmt::format("{:.9g} {:.9g}\n", strain[i], eta_r[i]);
    all_hi = std::max(all_hi, eta_r[i]);
    if (i >= ss.cut_index) {
      retained_hi = std::max(retained_hi, eta_r[i]);
      retained_lo = std::min(retained_lo, eta_r[i]);
    }
  }
  GnuplotFigure fig(output, options.sources_dir);
  std::string plot = "plot " + fig.data("series.dat", raw) +
                     fmt::format(" using 1:2 with lines lw 1 lc rgb '#A0A0A0' "
                                 "title 'instantaneous'");
  std::string extra;
  const bool have_mean = std::isfinite(ss.mean) && ss.cut_index < strain.size();
  if (have_mean) {
    const double se = std::isfinite(ss.std_error) ? ss.std_error : 0;
    const std::string band = fmt::format("{0:.9g} {1:.9g} {2:.9g}\n{3:.9g} {1:.9g} {2:.9g}\n",
                                         ss.cut_strain, ss.mean - se, ss.mean + se,
                                         strain.back());
    const std::string mean_line = fmt::format("{0:.9g} {1:.9g}\n{2:.9g} {1:.9g}\n", ss.cut_strain,
                                              ss.mean, strain.back());
    plot += ", \\\n     " + fig.data("band.dat", band) +
            fmt::format(" using 1:2:3 with filledcurves fs transparent solid 0.35 noborder "
                        "lc rgb '{}' notitle", kVermillion);
    plot += ", \\\n     " + fig.data("mean.dat", mean_line) +
            fmt::format(" using 1:2 with lines lw 3 lc rgb '{}' "
                        "title \"{}: ⟨{{/:Italic η}}_r⟩ = {} (± s.e.)\"",
                        kVermillion, ss.no_plateau ? "mean after the cut" : "steady state",
                        format_with_error(ss.mean, se));
    plot += fmt::format(", \\\n     keyentry with lines dt 2 lw 2 lc rgb '{}' "
                        "title \"end of transient, {{/:Italic γ̇t}} = {:.2f}\"",
                        kGrey, ss.cut_strain);
    // Up to the top of the data only: the key lives in the headroom above (set offsets).
    extra += fmt::format("set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 0.69 nohead dt 2 "
                         "lw 2 lc rgb '{1}' back\n", ss.cut_strain, kGrey);
  }
  if (ss.no_plateau || ss.error_uncertain) {
    // Above the graph, two reasons a line, so a long list never runs over data or key.
    std::string doubts;
    if (ss.no_plateau) doubts = "no plateau: " + ss.no_plateau_reason;
    if (ss.error_uncertain)
      doubts += (doubts.empty() ? "" : "; ") + ("error uncertain: " + ss.error_uncertain_reason);
    std::string reasons = enhanced_escape(doubts);
    int lines = 1, count = 0;
    for (std::size_t pos = 0; (pos = reasons.find("; ", pos)) != std::string::npos; pos += 2) {
      if (++count % 2 == 0) {
        reasons.replace(pos, 2, ";\\n");
        ++lines;
      }
    }
    // Lines of the 16-point label are ~0.75 character heights of the 22-point default.
    const double reasons_top = 0.75 * lines + 0.1;
    extra += fmt::format("set label 2 \"{}\" at graph 0, graph 1 offset 0, {} left "
                         "front font ',16' tc rgb '{}'\n", reasons, reasons_top, kVermillion);
    double top = reasons_top + 1.0;
    if (!options.title.empty()) {  // the title moves above the reasons
      extra += fmt::format("unset title\nset label 3 {} at graph 0.5, graph 1 offset 0, {} "
                           "center noenhanced\n", gnuplot_quote(options.title), top + 0.2);
      top += 1.2;
    }
    extra += fmt::format("set tmargin {:.1f}\n", top + 0.8);
  }
  // A start-up overshoot far above the plateau would flatten it: clip the view instead.
  const double view_hi = retained_lo + 4 * (retained_hi - retained_lo);
  if (have_mean && std::isfinite(retained_hi) && all_hi > view_hi)
    extra += fmt::format("set yrange [*:{:.9g}]\n", view_hi);

  std::string body = common_style(options);
  body += "set xlabel 'strain {/:Italic γ̇t}'\n"
          "set ylabel '{/:Italic η}_r = {/:Italic σ}_{xy}/{/:Italic η}_f{/:Italic γ̇}' "
          "offset 1,0\n"
          "set key top right\nset offsets 0, 0, graph 0.45, 0\n";
  body += fmt::format("set xrange [0:{:.9g}]\n", strain.back());
  body += extra + plot + "\n";
  fig.render(body);
}

}  // namespace rheo::analysis
