#include "analysis/protocol_plots.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "analysis/gnuplot_figure.h"

namespace rheo::analysis {
namespace {

// Okabe-Ito, as plots.cpp.
constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000"};
constexpr const char* kGrey = "#555555";

const char* colour(std::size_t k) { return kPalette[k % (sizeof kPalette / sizeof *kPalette)]; }

std::string style(const PlotOptions& options) {
  std::string s =
      "set border lw 1.5\nset tics scale 1.5, 0.75\nset key spacing 1.25 samplen 2.5\n"
      "set bars small\nset lmargin 11\nset bmargin 4\n";
  if (!options.title.empty()) s += "set title " + gnuplot_quote(options.title) + " noenhanced\n";
  return s;
}

void add(std::string& plot, const std::string& clause) {
  plot += (plot.empty() ? "plot " : ", \\\n     ") + clause;
}

}  // namespace

void plot_moduli_sweeps(const std::vector<ModuliSweep>& sweeps,
                        const std::filesystem::path& output, const PlotOptions& options) {
  GnuplotFigure fig(output, options.sources_dir);
  std::string plot;
  bool skipped = false;
  const bool frequency = !sweeps.empty() && sweeps.front().kind == SweepKind::kFrequency;
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    const ModuliSweep& s = sweeps[k];
    std::string storage, loss;
    for (const ModuliRow& r : s.rows) {
      const double x = frequency ? r.angular_frequency : r.strain_amplitude;
      const auto line = [&](const MeanWithError& m) {
        const double e = std::isfinite(m.std_error) ? std::min(m.std_error, 0.999 * m.mean) : 0;
        return fmt::format("{:.9g} {:.9g} {:.9g}\n", x, m.mean, e);
      };
      if (std::isfinite(r.storage.mean) && r.storage.mean > 0) storage += line(r.storage);
      else skipped = true;
      if (std::isfinite(r.loss.mean) && r.loss.mean > 0) loss += line(r.loss);
      else skipped = true;
    }
    const std::string label = fmt::format("φ = {:.4g}, {} = {:.4g}", s.phi,
                                          frequency ? "γ_0" : "ω", s.fixed);
    if (!storage.empty())
      add(plot, fig.data(fmt::format("storage{}.dat", k), storage) +
                    fmt::format(" using 1:2:3 with yerrorlines pt 7 ps 1.5 lw 1.5 dt 2 lc rgb "
                                "'{}' title \"G′, {}\"", colour(k), label));
    if (!loss.empty())
      add(plot, fig.data(fmt::format("loss{}.dat", k), loss) +
                    fmt::format(" using 1:2:3 with yerrorlines pt 4 ps 1.5 lw 1.5 lc rgb '{}' "
                                "title \"G″, {}\"", colour(k), label));
  }
  if (plot.empty()) throw std::invalid_argument("no positive G' or G'' to plot");
  if (skipped)
    add(plot, "keyentry title 'values ≤ 0 not shown (log axis)'");
  std::string body = style(options);
  body += frequency ? "set xlabel '{/:Italic ω}'\n" : "set xlabel 'strain amplitude {/:Italic γ}_0'\n";
  body += "set ylabel \"{/:Italic G}′, {/:Italic G}″ / {/:Italic η}_f{/:Italic ω}\" offset 1,0\n"
          "set logscale xy\nset format y '10^{%L}'\nset key outside top center horizontal\n"
          "set offsets graph 0.05, graph 0.05, 0, 0\n";
  fig.render(body + plot + "\n");
}

void plot_strain_curves(const std::vector<StrainCurve>& curves, const std::string& xlabel,
                        const std::filesystem::path& output, const PlotOptions& options) {
  GnuplotFigure fig(output, options.sources_dir);
  std::string plot;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const StrainCurve& c = curves[k];
    std::string data;
    const bool band = c.std_error.size() == c.mean.size();
    for (std::size_t i = 0; i < c.strain.size() && i < c.mean.size(); ++i) {
      if (!std::isfinite(c.strain[i]) || !std::isfinite(c.mean[i])) continue;
      const double e = band && std::isfinite(c.std_error[i]) ? c.std_error[i] : 0;
      data += fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", c.strain[i], c.mean[i],
                          c.mean[i] - e, c.mean[i] + e);
    }
    if (data.empty()) continue;
    const std::string file = fig.data(fmt::format("curve{}.dat", k), data);
    if (band)
      add(plot, file + fmt::format(" using 1:3:4 with filledcurves fs transparent solid 0.25 "
                                   "noborder lc rgb '{}' notitle", colour(k)));
    add(plot, file + fmt::format(" using 1:2 with lines lw 2 lc rgb '{}' title {} noenhanced",
                                 colour(k), gnuplot_quote(c.label)));
    if (std::isfinite(c.reference))
      add(plot, fmt::format("{:.9g} with lines dt 2 lw 2 lc rgb '{}' notitle", c.reference,
                            colour(k)));
  }
  if (plot.empty()) throw std::invalid_argument("no finite eta_r to plot");
  std::string body = style(options);
  body += "set xlabel " + gnuplot_quote(xlabel) + "\n";
  body += "set ylabel '{/:Italic η}_r = {/:Italic σ}_{xy}/{/:Italic η}_f{/:Italic γ̇}' offset 1,0\n"
          "set key bottom right\n";
  if (!curves.empty() && std::isfinite(curves.front().reference))
    plot += ", \\\n     keyentry with lines dt 2 lw 2 lc rgb '" + std::string(kGrey) +
            "' title 'steady η_r before (dashed)'";
  fig.render(body + plot + "\n");
}

void plot_lissajous(const LissajousCycle& c, const std::filesystem::path& output,
                    const PlotOptions& options) {
  const double g0 = c.strain_amplitude, w = c.angular_frequency;
  if (!(g0 > 0) || !(w > 0) || !(c.eta_f > 0))
    throw std::invalid_argument("strain amplitude, frequency and eta_f must be positive");
  const double stress_unit = c.eta_f * g0 * w;  // the stress of eta_f at the peak rate
  std::string data;
  for (std::size_t i = 0; i < c.strain.size(); ++i)
    data += fmt::format("{:.9g} {:.9g} {:.9g}\n", c.strain[i] / g0, c.shear_rate[i] / (g0 * w),
                        c.shear_stress[i] / stress_unit);
  if (data.empty()) throw std::invalid_argument("no samples in the cycle");
  if (!c.strain.empty()) data += fmt::format("{:.9g} {:.9g} {:.9g}\n", c.strain[0] / g0,
                                             c.shear_rate[0] / (g0 * w),
                                             c.shear_stress[0] / stress_unit);  // closed
  // First harmonic: sigma_1 = G' gamma_0 sin(theta) + G'' gamma_0 cos(theta).
  std::string ellipse;
  for (int k = 0; k <= 200; ++k) {
    const double theta = 2 * M_PI * k / 200;
    ellipse += fmt::format("{:.9g} {:.9g} {:.9g}\n", std::sin(theta), std::cos(theta),
                           (c.storage_modulus * std::sin(theta) + c.loss_modulus * std::cos(theta)) *
                               g0 / stress_unit);
  }
  GnuplotFigure fig(output, options.sources_dir);
  const std::string samples = fig.data("cycle.dat", data);
  const std::string first = fig.data("first_harmonic.dat", ellipse);
  const std::string y = "set ylabel '{/:Italic σ}_{xy} / {/:Italic η}_f{/:Italic γ}_0{/:Italic ω}'"
                        " offset 1,0\n";
  std::string body = style(options);
  body += "unset title\n";
  body += fmt::format("set multiplot layout 1,2 title {} noenhanced\n",
                      gnuplot_quote(options.title.empty() ? fmt::format("cycle {}", c.index)
                                                          : options.title + fmt::format(", cycle {}", c.index)));
  body += "set key below\nset size ratio 1\n";
  body += "set xlabel '{/:Italic γ} / {/:Italic γ}_0'\n" + y;
  body += "plot " + samples + " using 1:3 with lines lw 2.5 lc rgb '#0072B2' title 'elastic', \\\n"
          "     " + first + " using 1:3 with lines dt 2 lw 1.5 lc rgb '" + kGrey +
          "' title 'first harmonic'\n";
  body += "set xlabel '{/:Italic γ̇} / {/:Italic γ}_0{/:Italic ω}'\n" + y;
  body += "plot " + samples + " using 2:3 with lines lw 2.5 lc rgb '#D55E00' title 'viscous', \\\n"
          "     " + first + " using 2:3 with lines dt 2 lw 1.5 lc rgb '" + kGrey +
          "' title 'first harmonic'\n";
  body += "unset multiplot\n";
  fig.render(body);
}

}  // namespace rheo::analysis
