#include "analysis/thickening_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "analysis/gnuplot_figure.h"
#include "analysis/thickening_state.h"
#include "analysis/value_format.h"

namespace rheo::analysis {
namespace {

// Okabe-Ito, as plots.cpp.
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                    "#56B4E9"};
constexpr int kPoints[] = {7, 5, 9, 11, 13, 15};
constexpr const char* kGrey = "#555555";

void add_clause(std::string& plot, const std::string& clause) {
  plot += (plot.empty() ? "plot " : ", \\\n     ") + clause;
}

std::string common_style(const PlotOptions& options) {
  std::string s =
      "set border lw 1.5\nset tics scale 1.5, 0.75\nset key spacing 1.25 samplen 2.5\n"
      "set bars small\nset lmargin 11\nset bmargin 4\n";
  if (!options.title.empty()) s += "set title " + gnuplot_quote(options.title) + " noenhanced\n";
  return s;
}

const WyartCatesFit* converged(const WyartCatesFit* fit) {
  return fit && fit->converged ? fit : nullptr;
}

// A lower error bar that stays on a log axis.
double bar(const MeanWithError& v) {
  return std::min(std::isfinite(v.std_error) ? v.std_error : 0.0, 0.999 * v.mean);
}

bool positive(const MeanWithError& v) { return std::isfinite(v.mean) && v.mean > 0; }

// The rows by phi (rows are sorted by phi): each phi's index list.
std::vector<std::pair<double, std::vector<std::size_t>>> by_phi(
    const std::vector<ThickeningRow>& rows) {
  std::vector<std::pair<double, std::vector<std::size_t>>> groups;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (groups.empty() || groups.back().first != rows[i].phi) groups.push_back({rows[i].phi, {}});
    groups.back().second.push_back(i);
  }
  return groups;
}

void stress_range(const std::vector<ThickeningRow>& rows, double* lo, double* hi) {
  *lo = INFINITY;
  *hi = 0;
  for (const auto& r : rows)
    if (positive(r.stress)) {
      *lo = std::min(*lo, r.stress.mean);
      *hi = std::max(*hi, r.stress.mean);
    }
}

// ln-spaced stresses from lo/3 to 3 hi.
std::vector<double> stress_grid(double lo, double hi, int n = 300) {
  std::vector<double> s;
  const double a = std::log(lo / 3), b = std::log(hi * 3);
  for (int k = 0; k < n; ++k) s.push_back(std::exp(a + (b - a) * k / (n - 1)));
  return s;
}

// The fitted parameters, a label in the lower right corner (a key that wide would be left
// out by gnuplot).
std::string law_label(const WyartCatesFit& f) {
  return fmt::format("set label 1 \"{{/:Italic φ}}_0 = {}, {{/:Italic φ}}_μ = {}\\n"
                     "s* = {}, {{/:Italic β}} = {}\" at graph 0.97, graph 0.12 right front\n",
                     format_with_error(f.value("phi_0"), f.error("phi_0")),
                     format_with_error(f.value("phi_mu"), f.error("phi_mu")),
                     format_with_error(f.value("s_star"), f.error("s_star")),
                     format_with_error(f.value("beta"), f.error("beta")));
}

std::string log_axes() {
  return "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
         "set mxtics 10\nset mytics 10\n"
         "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n";
}

// eta_r (y) against the stress or the rate (x): shared by the first two figures.
void plot_eta_against(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                      bool rate, const std::filesystem::path& output,
                      const PlotOptions& options) {
  const auto groups = by_phi(rows);
  const WyartCatesFit* law = converged(fit);
  double s_lo, s_hi;
  stress_range(rows, &s_lo, &s_hi);
  GnuplotFigure fig(output, options.sources_dir);
  std::string plot;
  bool any = false;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const char* colour = kColours[g % 6];
    std::string data;
    for (std::size_t i : groups[g].second) {
      const auto& r = rows[i];
      const MeanWithError& x = rate ? r.shear_rate : r.stress;
      if (!positive(x) || !positive(r.eta_r)) continue;  // not on a log axis
      data += fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", x.mean, r.eta_r.mean, bar(x),
                          bar(r.eta_r));
    }
    if (data.empty()) continue;
    any = true;
    // Rate figure: joined in stress order, so an S shape shows as a line that turns back.
    add_clause(plot, fig.data(fmt::format("phi{}.dat", g), data) +
                         fmt::format(" using 1:2:3:4 with xyerrorbars pt {} ps 1.5 lw 1.5 lc rgb "
                                     "'{}' title '{{/:Italic φ}} = {:.4g}'",
                                     kPoints[g % 6], colour, groups[g].first));
    if (rate)
      add_clause(plot, "'' using 1:2 with lines lw 1 dt 3 lc rgb '" + std::string(colour) +
                           "' notitle");
    if (!law) continue;
    std::string curve;
    const WyartCatesParameters p = law->parameters();
    for (double s : stress_grid(s_lo, s_hi)) {
      const double eta = wyart_cates_eta_r(groups[g].first, s, p);
      if (!std::isfinite(eta)) break;  // shear jammed from here on
      curve += fmt::format("{:.9g} {:.9g}\n", rate ? s / eta : s, eta);
    }
    if (!curve.empty())
      add_clause(plot, fig.data(fmt::format("law{}.dat", g), curve) +
                           fmt::format(" using 1:2 with lines lw 2 lc rgb '{}' notitle", colour));
  }
  if (!any)
    throw std::invalid_argument(std::string("no point with a positive, finite eta_r and ") +
                                (rate ? "shear rate" : "stress") + " to plot");
  if (law)
    add_clause(plot, fmt::format("keyentry with lines lw 2 lc rgb '{}' title 'fitted "
                                 "Wyart–Cates law'", kGrey));
  std::string body = common_style(options);
  body += rate ? "set xlabel '{/:Italic γ̇η}_f/{/:Italic σ}* (measured)'\n"
               : "set xlabel '{/:Italic σ}_{xy}/{/:Italic σ}* (measured)'\n";
  body += "set ylabel '{/:Italic η}_r = {/:Italic σ}_{xy}/{/:Italic η}_f{/:Italic γ̇}' "
          "offset 1,0\n";
  // Where the curves leave room: above the low-stress plateaus, left of the S-curves' tops.
  body += rate ? "set key top right\n" : "set key top left\n";
  body += log_axes() + (law ? law_label(*law) : "") +
          plot + "\n";
  fig.render(body);
}

}  // namespace

void plot_thickening_viscosity(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                               const std::filesystem::path& output,
                               const PlotOptions& options) {
  plot_eta_against(rows, fit, false, output, options);
}

void plot_thickening_rate(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                          const std::filesystem::path& output, const PlotOptions& options) {
  plot_eta_against(rows, fit, true, output, options);
}

void plot_thickening_state(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                           const DstOnset* onset, const std::filesystem::path& output,
                           const PlotOptions& options) {
  const WyartCatesFit* law = converged(fit);
  std::string cst, dst, jammed;
  double phi_lo = INFINITY, phi_hi = -INFINITY, s_lo, s_hi;
  stress_range(rows, &s_lo, &s_hi);
  const WyartCatesParameters p = law ? law->parameters() : WyartCatesParameters{};
  for (const auto& r : rows) {
    if (!std::isfinite(r.phi) || !positive(r.stress)) continue;
    const std::string line = fmt::format("{:.9g} {:.9g} {:.9g}\n", r.phi, r.stress.mean,
                                         bar(r.stress));
    const double slope = law ? local_thickening_slope(r.phi, r.stress.mean, p) : 0.0;
    (std::isinf(slope) ? jammed : slope < 1 ? cst : dst) += line;
    phi_lo = std::min(phi_lo, r.phi);
    phi_hi = std::max(phi_hi, r.phi);
  }
  if (cst.empty() && dst.empty() && jammed.empty())
    throw std::invalid_argument("no point with a finite phi and positive stress to plot");

  GnuplotFigure fig(output, options.sources_dir);
  std::string plot, extra;
  const char* cst_title = law ? "flowing, fitted slope < 1" : "simulation";
  if (!cst.empty())
    add_clause(plot, fig.data("cst.dat", cst) +
                         fmt::format(" using 1:2:3 with yerrorbars pt 7 ps 1.5 lw 1.5 lc rgb "
                                     "'{}' title '{}'", kColours[0], cst_title));
  if (!dst.empty())
    add_clause(plot, fig.data("dst.dat", dst) +
                         fmt::format(" using 1:2:3 with yerrorbars pt 5 ps 1.5 lw 1.5 lc rgb "
                                     "'{}' title 'fitted slope ≥ 1 (DST)'", kColours[1]));
  if (!jammed.empty())
    add_clause(plot, fig.data("jammed.dat", jammed) +
                         fmt::format(" using 1:2:3 with yerrorbars pt 2 ps 2 lw 2 lc rgb "
                                     "'{}' title 'beyond the fitted {{/:Italic φ}}_J'", kGrey));
  if (law) {
    std::string jamming, lower, upper;
    for (double s : stress_grid(s_lo, s_hi, 400))
      jamming += fmt::format("{:.9g} {:.9g}\n", wyart_cates_phi_j(s, p), s);
    add_clause(plot, fig.data("phi_j.dat", jamming) +
                         fmt::format(" using 1:2 with lines lw 2.5 lc rgb '{}' title "
                                     "'{{/:Italic φ}}_J({{/:Italic σ}}/{{/:Italic σ}}*)'",
                                     kGrey));
    phi_hi = std::max(phi_hi, std::max(p.phi_0, p.phi_mu));
    phi_lo = std::min(phi_lo, std::min(p.phi_0, p.phi_mu));
    if (onset && onset->found) {
      // The DST region: where the local slope is >= 1, from phi_DST to phi_0.
      const double a = onset->phi, b = p.phi_0;
      for (int k = 0; k <= 200; ++k) {
        const double phi = a + (b - a) * (1 - std::pow(1 - k / 200.0, 2)) * (1 - 1e-9);
        const DstStressRange d = dst_stress_range(phi, p);
        if (!d.dst) continue;
        lower += fmt::format("{:.9g} {:.9g}\n", phi, d.low);
        if (std::isfinite(d.high) && phi < p.phi_mu)
          upper += fmt::format("{:.9g} {:.9g}\n", phi, d.high);
      }
      if (!lower.empty())
        add_clause(plot, fig.data("dst_low.dat", lower) +
                             fmt::format(" using 1:2 with lines lw 2 dt 4 lc rgb '{}' title "
                                         "'DST region (fitted slope = 1)'", kColours[1]));
      if (!upper.empty())
        add_clause(plot, fig.data("dst_high.dat", upper) +
                             fmt::format(" using 1:2 with lines lw 2 dt 4 lc rgb '{}' notitle",
                                         kColours[1]));
      add_clause(plot, fmt::format("keyentry with lines dt 2 lw 2 lc rgb '{}' title "
                                   "\"{{/:Italic φ}}_{{DST}} = {}\"",
                                   kColours[1], format_with_error(onset->phi, onset->phi_err)));
      extra = fmt::format("set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 2 lw 2 "
                          "lc rgb '{1}'\n", onset->phi, kColours[1]);
    }
  }
  const double pad = std::max(0.005, 0.05 * (phi_hi - phi_lo));
  std::string body = common_style(options);
  body += fmt::format("set xrange [{:.9g}:{:.9g}]\nset yrange [{:.9g}:{:.9g}]\n", phi_lo - pad,
                      phi_hi + pad, s_lo / 3, s_hi * 3);
  body += "set xlabel '{/:Italic φ}'\nset ylabel '{/:Italic σ}_{xy}/{/:Italic σ}*' offset 1,0\n"
          "set logscale y\nset format y '10^{%L}'\nset mytics 10\n"
          "set key below maxrows 3\n" +  // six entries: below the plot, never over points
          extra + plot + "\n";
  fig.render(body);
}

void plot_frictional_fraction(const std::vector<ThickeningRow>& rows, const WyartCatesFit* fit,
                              const std::filesystem::path& output,
                              const PlotOptions& options) {
  const auto groups = by_phi(rows);
  double s_lo, s_hi;
  stress_range(rows, &s_lo, &s_hi);
  GnuplotFigure fig(output, options.sources_dir);
  std::string plot;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::string data;
    for (std::size_t i : groups[g].second) {
      const auto& r = rows[i];
      if (!positive(r.stress) || !std::isfinite(r.frictional_fraction)) continue;
      data += fmt::format("{:.9g} {:.9g} {:.9g}\n", r.stress.mean, r.frictional_fraction,
                          bar(r.stress));
    }
    if (data.empty()) continue;
    add_clause(plot, fig.data(fmt::format("phi{}.dat", g), data) +
                         fmt::format(" using 1:2:3 with xerrorbars pt {} ps 1.5 lw 1.5 lc rgb "
                                     "'{}' title '{{/:Italic φ}} = {:.4g}', \\\n     '' using "
                                     "1:2 with lines lw 1 dt 3 lc rgb '{}' notitle",
                                     kPoints[g % 6], kColours[g % 6], groups[g].first,
                                     kColours[g % 6]));
  }
  if (plot.empty()) throw std::invalid_argument("no point with a frictional fraction to plot");
  if (const WyartCatesFit* law = converged(fit)) {
    std::string curve;
    const WyartCatesParameters p = law->parameters();
    for (double s : stress_grid(s_lo, s_hi))
      curve += fmt::format("{:.9g} {:.9g}\n", s, wyart_cates_fraction_frictional(s, p));
    add_clause(plot, fig.data("law.dat", curve) +
                         fmt::format(" using 1:2 with lines lw 2 dt 2 lc rgb '{}' title "
                                     "'fitted {{/:Italic f}} = exp(−(s*/s)^{{/:Italic β}})'",
                                     kGrey));
  }
  std::string body = common_style(options);
  body += "set xlabel '{/:Italic σ}_{xy}/{/:Italic σ}* (measured)'\n"
          "set ylabel 'frictional share of contacts' offset 1,0\n"
          "set logscale x\nset format x '10^{%L}'\nset mxtics 10\nset yrange [-0.05:1.05]\n"
          "set key top left\n" + plot + "\n";
  fig.render(body);
}

}  // namespace rheo::analysis
