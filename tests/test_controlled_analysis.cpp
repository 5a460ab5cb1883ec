// Runs under stress and pressure control (analyse_run with a RunControl, docs/analysis.md
// "Controlled runs"): the cut on the controlled output, the quantities against the values
// the synthetic series were built from, the rate mode unchanged, analysis_json round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/analysis_record.h"
#include "analysis/rheology_quantities.h"
#include "synthetic_stress.h"

namespace rheo::analysis {
namespace {

using testing::Gaussian;

// AR(1) noise of unit variance with statistical inefficiency g.
class Ar1 {
 public:
  Ar1(std::uint64_t seed, double g) : normal_(seed), rho_((g - 1) / (g + 1)), x_(normal_()) {}
  double operator()() {
    const double v = x_;
    x_ = rho_ * x_ + std::sqrt(1 - rho_ * rho_) * normal_();
    return v;
  }

 private:
  Gaussian normal_;
  double rho_, x_;
};

constexpr double kEtaF = 0.2;

// Stress held at S: the rate relaxes from (1 + overshoot) gdot_ss to gdot_ss over `decay`
// strain units with 10 % correlated noise; sigma_xy = S with 2 % noise, P_yy = S / mu.
struct StressRun {
  double target = 0.02;   // S
  double rate_ss = 0.01;  // gdot_ss
  double overshoot = 2.0;
  double decay = 0.4;
  double mu = 0.4;
  double strain = 8;
  std::uint64_t seed = 7;
};

StressSeries stress_series(const StressRun& r) {
  Ar1 rate_noise(r.seed, 20), stress_noise(r.seed + 1, 10), p_noise(r.seed + 2, 10);
  const double dt = 0.001 / r.rate_ss;  // about 0.001 strain per sample at steady state
  StressSeries series;
  double strain = 0, time = 0;
  for (std::int64_t i = 0; strain < r.strain; ++i) {
    const double rate = r.rate_ss * (1 + r.overshoot * std::exp(-strain / r.decay)) *
                        (1 + 0.1 * rate_noise());
    const double sigma = r.target * (1 + 0.02 * stress_noise());
    const double p_yy = r.target / r.mu * (1 + 0.05 * p_noise());
    StressSample s;
    s.step = i * 100;
    s.time = time;
    s.strain = strain;
    s.shear_rate = rate;
    s.volume_fraction = 0.5;
    s.pressure = {1.1 * p_yy, p_yy, 0.9 * p_yy, -sigma, 0, 0};
    series.samples.push_back(s);
    strain += rate * dt;
    time += dt;
  }
  return series;
}

TEST(ControlledAnalysis, StressControlCutsAfterTheRateTransient) {
  const StressRun r;
  const StressSeries series = stress_series(r);
  const RunControl control{ControlMode::stress, r.target / kEtaF, r.target, 0.5};
  const RunRheology run = analyse_run(series, control, kEtaF);

  // The cut is the rate's: after the rate's own cut, later than eta_r's alone would need
  // only because eta_r follows 1/gdot; past the transient's e-folding many times over.
  const SteadyStateEstimate rate_alone = [&] {
    std::vector<double> strain, rate;
    for (const auto& s : series.samples) {
      strain.push_back(s.strain);
      rate.push_back(s.shear_rate);
    }
    return estimate_steady_state(strain, rate);
  }();
  EXPECT_GE(run.steady_state.cut_index, rate_alone.cut_index);
  EXPECT_EQ(run.output_steady_state.cut_index, run.steady_state.cut_index);
  // MSER stops where the transient is comparable to a batch's noise; the bias it leaves in
  // the mean, (amplitude at the cut) x (decay strain) / (retained span), is below the
  // rate's standard error.
  const MeanWithError& rate = run.quantities.shear_rate;
  const double span = series.samples.back().strain - run.steady_state.cut_strain;
  const double left = r.rate_ss * r.overshoot * std::exp(-run.steady_state.cut_strain / r.decay);
  EXPECT_LT(left * r.decay / span, rate.std_error) << "cut at " << run.steady_state.cut_strain;
  EXPECT_FALSE(run.steady_state.no_plateau) << run.steady_state.no_plateau_reason;

  // The measured rate and eta_r = S / (eta_f gdot_ss) within 2 standard errors; the rate's
  // error is the autocorrelated one (10 % noise, g = 20, ~6000 samples: ~0.05 %).
  EXPECT_NEAR(rate.mean, r.rate_ss, 2 * rate.std_error);
  EXPECT_GT(rate.std_error, 0);
  const double eta_expected = r.target / (kEtaF * r.rate_ss);
  const MeanWithError& eta = run.quantities.eta_r;
  EXPECT_NEAR(eta.mean, eta_expected, 2 * eta.std_error);
  const double rate_relative = rate.std_error / rate.mean;
  EXPECT_NEAR(eta.std_error / eta.mean, rate_relative, 0.5 * rate_relative)
      << "eta_r's relative error is the rate's and the stress's combined (stress: 2 %, g = 10)";
  EXPECT_EQ(run.steady_state.mean, eta.mean);  // the steady state reports eta_r's ratio

  // sigma_xy, P_yy and their ratios; phi is the fixed one, exact.
  EXPECT_NEAR(run.quantities.shear_stress.mean, r.target,
              2 * run.quantities.shear_stress.std_error);
  EXPECT_NEAR(run.quantities.mu_yy.mean, r.mu, 2 * run.quantities.mu_yy.std_error);
  const double j = kEtaF * r.rate_ss * r.mu / r.target;
  EXPECT_NEAR(run.quantities.viscous_number_yy.mean, j,
              2 * run.quantities.viscous_number_yy.std_error);
  EXPECT_EQ(run.quantities.volume_fraction.mean, 0.5);
  EXPECT_EQ(run.quantities.volume_fraction.std_error, 0);
  EXPECT_EQ(run.control.mode, ControlMode::stress);
}

// Pressure held at P_yy = P at an imposed rate: phi relaxes from 0.9 phi_ss to phi_ss. The
// minimum transient strain is lowered to 0.2 so that eta_r (no transient) could be cut
// there: the cut must wait for phi.
TEST(ControlledAnalysis, PressureControlCutsAfterTheVolumeFractionTransient) {
  const double rate = 0.01, p = 0.05, mu = 0.35, phi_ss = 0.56, decay = 0.25, amplitude = 0.1;
  Ar1 phi_noise(11, 30), p_noise(12, 10), s_noise(13, 10);
  StressSeries series;
  for (std::int64_t i = 0; i <= 8000; ++i) {
    const double strain = 0.001 * static_cast<double>(i);
    StressSample s;
    s.step = i * 100;
    s.time = strain / rate;
    s.strain = strain;
    s.shear_rate = rate;
    s.volume_fraction =
        phi_ss * (1 - amplitude * std::exp(-strain / decay)) * (1 + 0.003 * phi_noise());
    const double p_yy = p * (1 + 0.05 * p_noise());
    const double sigma = mu * p * (1 + 0.05 * s_noise());
    s.pressure = {p_yy, p_yy, p_yy, -sigma, 0, 0};
    series.samples.push_back(s);
  }
  const RunControl control{ControlMode::pressure, rate, p, NAN};
  SteadyStateOptions options;
  options.min_transient_strain = 0.2;
  const RunRheology run = analyse_run(series, control, kEtaF, options);

  // eta_r has no transient: its cut alone sits near the minimum strain; phi's is later (at
  // 0.2 the transient is 15 noise levels), and the bias it leaves (as above) is below phi's
  // standard error.
  const SteadyStateEstimate eta_alone = estimate_steady_state(
      sample_strains(series, rate), reduced_viscosity_series(series, rate, kEtaF), options);
  EXPECT_GT(run.steady_state.cut_index, eta_alone.cut_index);
  const MeanWithError& phi = run.quantities.volume_fraction;
  const double span = 8.0 - run.steady_state.cut_strain;
  const double left = phi_ss * amplitude * std::exp(-run.steady_state.cut_strain / decay);
  EXPECT_LT(left * decay / span, phi.std_error) << "cut at " << run.steady_state.cut_strain;
  EXPECT_NEAR(phi.mean, phi_ss, 2 * phi.std_error);
  EXPECT_GT(phi.std_error, 0);
  EXPECT_EQ(run.output_steady_state.mean, run.output_steady_state.mean);  // estimated
  EXPECT_NEAR(run.output_steady_state.mean, phi.mean, 1e-12);

  // The rate is imposed: exact. eta_r = mu P / (eta_f gdot), J_yy = eta_f gdot / P.
  EXPECT_EQ(run.quantities.shear_rate.mean, rate);
  EXPECT_EQ(run.quantities.shear_rate.std_error, 0);
  const MeanWithError& eta = run.quantities.eta_r;
  EXPECT_NEAR(eta.mean, mu * p / (kEtaF * rate), 2 * eta.std_error);
  const MeanWithError& j = run.quantities.viscous_number_yy;
  EXPECT_NEAR(j.mean, kEtaF * rate / p, 2 * j.std_error);
  EXPECT_NEAR(run.quantities.mu_yy.mean, mu, 2 * run.quantities.mu_yy.std_error);
  EXPECT_NEAR(run.quantities.pressure_yy.mean, p, 2 * run.quantities.pressure_yy.std_error);
}

TEST(ControlledAnalysis, ADoubtOfTheOutputIsTheRunsWithItsName) {
  // phi still climbing at the end: the run drifts, and says it is the volume fraction.
  const double rate = 0.01;
  StressSeries series;
  Gaussian normal(3);
  for (std::int64_t i = 0; i <= 3000; ++i) {
    const double strain = 0.001 * static_cast<double>(i);
    StressSample s;
    s.time = strain / rate;
    s.step = i;
    s.volume_fraction = 0.5 + 0.02 * strain + 1e-4 * normal();
    s.pressure = {0.05, 0.05, 0.05, -0.02 * (1 + 0.01 * normal()), 0, 0};
    series.samples.push_back(s);
  }
  const RunRheology run = analyse_run(series, {ControlMode::pressure, rate, 0.05, NAN}, kEtaF);
  EXPECT_TRUE(run.steady_state.no_plateau);
  EXPECT_NE(run.steady_state.no_plateau_reason.find("volume fraction: significant drift"),
            std::string::npos) << run.steady_state.no_plateau_reason;
}

TEST(ControlledAnalysis, RateModeIsTheSeedsAnalysisBitForBit) {
  testing::SyntheticRun synthetic;
  const StressSeries series = testing::synthetic_stress_series(synthetic, 0.01, kEtaF);
  const RunRheology old_call = analyse_run(series, 0.01, kEtaF);
  RunControl control;
  control.shear_rate = 0.01;
  const RunRheology new_call = analyse_run(series, control, kEtaF);
  for (auto m : kRheologyQuantityMembers) {
    const MeanWithError a = old_call.quantities.*m, b = new_call.quantities.*m;
    if (std::isnan(a.mean)) {
      EXPECT_TRUE(std::isnan(b.mean));
    } else {
      EXPECT_EQ(a.mean, b.mean);
      EXPECT_EQ(a.std_error, b.std_error);
    }
  }
  EXPECT_EQ(old_call.steady_state.cut_index, new_call.steady_state.cut_index);
  // The new quantities in rate mode: the imposed rate, exact; phi unknown (not given).
  EXPECT_EQ(old_call.quantities.shear_rate.mean, 0.01);
  EXPECT_EQ(old_call.quantities.shear_rate.std_error, 0);
  EXPECT_TRUE(std::isnan(old_call.quantities.volume_fraction.mean));
  // P_yy = 0.95 P in the synthetic series: mu_yy = mu_m / 0.95 and J_yy = J / 0.95.
  EXPECT_NEAR(old_call.quantities.mu_yy.mean, old_call.quantities.mu_m.mean / 0.95, 1e-12);
  EXPECT_NEAR(old_call.quantities.viscous_number_yy.mean,
              old_call.quantities.viscous_number.mean / 0.95, 1e-12);
  // The eta_r, J and mu_m of the seed's path are these of a mean over eta_r (not changed).
  const SteadyStateEstimate direct = estimate_steady_state(
      sample_strains(series, 0.01), reduced_viscosity_series(series, 0.01, kEtaF));
  EXPECT_EQ(old_call.quantities.eta_r.mean, direct.mean);
}

TEST(ControlledAnalysis, SampleStrainIsTheAccumulatedOneWhenThereIsOne) {
  StressSample s;
  s.time = 200;
  EXPECT_DOUBLE_EQ(sample_strain(s, 0.01), 2.0);
  s.strain = 1.7;
  EXPECT_DOUBLE_EQ(sample_strain(s, 0.01), 1.7);
}

void expect_same(const MeanWithError& a, const MeanWithError& b, const char* what) {
  if (std::isnan(a.mean)) EXPECT_TRUE(std::isnan(b.mean)) << what;
  else EXPECT_EQ(a.mean, b.mean) << what;
  if (std::isnan(a.std_error)) EXPECT_TRUE(std::isnan(b.std_error)) << what;
  else EXPECT_EQ(a.std_error, b.std_error) << what;
}

TEST(ControlledAnalysis, AnalysisJsonRoundTripsTheControlledQuantities) {
  const StressRun r;
  const RunControl control{ControlMode::stress, r.target / kEtaF, r.target, 0.5};
  const RunRheology run = analyse_run(stress_series(r), control, kEtaF);
  const std::string json = analysis_record_json(run, 0.002, 5.5);
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["control"]["mode"], "stress");
  EXPECT_EQ(j["control"]["target"], r.target);
  EXPECT_EQ(j["output_steady_state"]["quantity"], "shear_rate");
  for (const char* key : {"shear_rate", "volume_fraction", "shear_stress", "pressure_yy",
                          "mu_yy", "viscous_number_yy"})
    EXPECT_TRUE(j.contains(key)) << key;

  const RunRheology back = run_rheology_from_json(json, control.shear_rate, kEtaF);
  for (auto m : kRheologyQuantityMembers) expect_same(run.quantities.*m, back.quantities.*m, "");
  EXPECT_EQ(back.control.mode, ControlMode::stress);
  EXPECT_EQ(back.control.target, r.target);
  EXPECT_EQ(back.control.volume_fraction, 0.5);
  EXPECT_EQ(back.output_steady_state.cut_index, run.output_steady_state.cut_index);
  EXPECT_EQ(back.output_steady_state.mean, run.output_steady_state.mean);
  EXPECT_EQ(back.output_steady_state.no_plateau, run.output_steady_state.no_plateau);

  // A rate run has no output_steady_state key; a record from before has none of the keys.
  testing::SyntheticRun synthetic;
  const RunRheology rate = analyse_run(testing::synthetic_stress_series(synthetic, 0.01, kEtaF),
                                       0.01, kEtaF);
  const nlohmann::json rj = nlohmann::json::parse(analysis_record_json(rate, {}, {}));
  EXPECT_FALSE(rj.contains("output_steady_state"));
  EXPECT_EQ(rj["control"]["mode"], "rate");
  const RunRheology old = run_rheology_from_json(
      R"({"eta_r":{"mean":8.5,"std_error":0.4},"mu_m":{"mean":0.3,"std_error":0.01}})", 0.01,
      kEtaF);
  EXPECT_EQ(old.control.mode, ControlMode::rate);
  EXPECT_EQ(old.control.shear_rate, 0.01);
  for (auto m : {&RheologyQuantities::shear_rate, &RheologyQuantities::volume_fraction,
                 &RheologyQuantities::shear_stress, &RheologyQuantities::pressure_yy,
                 &RheologyQuantities::mu_yy, &RheologyQuantities::viscous_number_yy}) {
    EXPECT_TRUE(std::isnan((old.quantities.*m).mean));
    EXPECT_TRUE(std::isnan((old.quantities.*m).std_error));
  }
  EXPECT_EQ(old.quantities.eta_r.mean, 8.5);
}

TEST(ControlledAnalysis, ReplicasCombineTheControlledQuantities) {
  StressRun a, b;
  b.seed = 99;
  const RunControl control{ControlMode::stress, a.target / kEtaF, a.target, 0.5};
  const RunRheology ra = analyse_run(stress_series(a), control, kEtaF);
  const RunRheology rb = analyse_run(stress_series(b), control, kEtaF);
  const EnsembleRheology e = combine_replicas({ra, rb});
  for (auto m : kRheologyQuantityMembers) {
    const MeanWithError x = ra.quantities.*m, y = rb.quantities.*m, c = e.quantities.*m;
    EXPECT_NEAR(c.mean, 0.5 * (x.mean + y.mean), 1e-12 * std::abs(c.mean));
    const double pooled = std::sqrt(x.std_error * x.std_error + y.std_error * y.std_error) / 2;
    const double between = std::abs(x.mean - y.mean) / 2;  // std (n - 1) / sqrt 2, n = 2
    EXPECT_NEAR(c.std_error, std::max(pooled, between), 1e-12 * c.std_error);
  }
  EXPECT_EQ(e.quantities.volume_fraction.mean, 0.5);
  EXPECT_EQ(e.quantities.volume_fraction.std_error, 0);
}

}  // namespace
}  // namespace rheo::analysis
