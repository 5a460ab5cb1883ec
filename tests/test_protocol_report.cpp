// The protocol reports: the linear-regime limit and the replica combination on known rows,
// then `flow-curve` and `series` on a store built here with synthetic oscillatory and
// reversal runs whose answers are known in closed form (run as the binary, exit statuses
// and the fields named in refusals checked; figures when gnuplot is there).
#include "temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/gnuplot_figure.h"
#include "analysis/protocol_report.h"
#include "store/results_store.h"

namespace rheo {
namespace {
using test_support::TempDir;
namespace fs = std::filesystem;
using analysis::MeanWithError;
using analysis::ModuliRow;

ModuliRow row(double gamma0, double loss, double error) {
  ModuliRow r;
  r.strain_amplitude = gamma0;
  r.loss = {loss, error};
  return r;
}

TEST(ProtocolReport, LinearLimitIsTheLastAmplitudeWithinFivePercent) {
  const auto limit = analysis::linear_limit(
      {row(0.01, 10, 0.1), row(0.1, 10.4, 0.1), row(0.3, 9.6, 0.1), row(1, 11, 0.2),
       row(3, 10, 0.1)});
  ASSERT_TRUE(limit.defined);
  EXPECT_FALSE(limit.whole_sweep);
  EXPECT_DOUBLE_EQ(limit.strain_amplitude, 0.3);  // -4 % still within; +10 % at 1 is not
  EXPECT_DOUBLE_EQ(limit.departure_amplitude, 1);
  EXPECT_NEAR(limit.departure, 0.1, 1e-12);
  EXPECT_NEAR(limit.departure_sigmas, 1 / std::hypot(0.2, 0.1), 1e-12);

  const auto flat = analysis::linear_limit({row(0.01, 10, 0.1), row(0.1, 10.2, 0.1)});
  EXPECT_TRUE(flat.whole_sweep);
  EXPECT_DOUBLE_EQ(flat.strain_amplitude, 0.1);
  EXPECT_FALSE(analysis::linear_limit({row(0.01, 10, 0.1)}).defined);
}

TEST(ProtocolReport, ReplicaMeansCombineAsCombineReplicas) {
  // Spread std/sqrt(n) = 1/sqrt(2) ... over the pooled sqrt(0.01 + 0.01)/2.
  const MeanWithError m = analysis::combine_replica_means({{9, 0.1}, {11, 0.1}});
  EXPECT_DOUBLE_EQ(m.mean, 10);
  EXPECT_NEAR(m.std_error, std::sqrt(2.0) / std::sqrt(2.0), 1e-12);
  // Agreeing replicas: the pooled error wins.
  const MeanWithError p = analysis::combine_replica_means({{10, 0.3}, {10, 0.4}});
  EXPECT_NEAR(p.std_error, 0.25, 1e-12);
  const MeanWithError one = analysis::combine_replica_means({{3, 0.2}});
  EXPECT_DOUBLE_EQ(one.std_error, 0.2);
}

constexpr double kEtaF = 0.2, kOmega = 0.1, kEta0 = 5, kB = 1, kG = 0.5;

// sigma = eta_f (eta0 gdot + b gdot^3 / omega^2) + G gamma: G'/(eta_f omega) = G/(eta_f w),
// G''/(eta_f omega) = eta0 + 3/4 b gamma_0^2, I3/I1 ~ b gamma_0^2 / 4 / that. Noise 1e-4
// of the peak stress.
StressSeries oscillation(double gamma0, std::mt19937& rng) {
  StressSeries series;
  const double period = 2 * M_PI / kOmega;
  const double peak = kEtaF * kOmega * gamma0 * (kEta0 + kB * gamma0 * gamma0);
  std::normal_distribution<double> noise(0, 1e-4 * peak);
  for (int i = 0; i < 64 * 6; ++i) {
    StressSample s;
    s.step = i;
    s.time = i * period / 64;
    s.strain = gamma0 * std::sin(kOmega * s.time);
    s.shear_rate = gamma0 * kOmega * std::cos(kOmega * s.time);
    const double sigma = kEtaF * (kEta0 * s.shear_rate +
                                  kB * std::pow(s.shear_rate, 3) / (kOmega * kOmega)) +
                         kG * kEtaF * kOmega * s.strain + noise(rng);
    s.pressure = {1, 1, 1, -sigma, 0, 0};
    series.samples.push_back(s);
  }
  return series;
}

// Forward at R to gamma_1 = 3 with eta_r = 10, then eta_r = 10 (1 - 0.6 exp(-(g - 0.5)^2 /
// 0.32)) to strain 5; noise 0.02 in eta_r.
constexpr double kRate = 0.02, kGamma1 = 3;
StressSeries reversal(std::mt19937& rng) {
  std::normal_distribution<double> noise(0, 0.02);
  StressSeries series;
  const double dg = 0.01, dt = dg / kRate;
  int step = 0;
  for (int i = 0; i * dg <= kGamma1 + 1e-12; ++i) {
    StressSample s;
    s.step = step++;
    s.time = i * dt;
    s.strain = i * dg;
    s.shear_rate = kRate;
    s.pressure = {1, 1, 1, -kEtaF * kRate * (10 + noise(rng)), 0, 0};
    series.samples.push_back(s);
  }
  for (int i = 1; i * dg <= 5 + 1e-12; ++i) {
    const double g = i * dg;
    StressSample s;
    s.step = step++;
    s.time = kGamma1 / kRate + i * dt;
    s.strain = kGamma1 - g;
    s.shear_rate = -kRate;
    const double eta = 10 * (1 - 0.6 * std::exp(-std::pow(g - 0.5, 2) / 0.32)) + noise(rng);
    s.pressure = {1, 1, 1, kEtaF * kRate * eta, 0, 0};
    series.samples.push_back(s);
  }
  return series;
}

PointRecord record(const nlohmann::json& json, const std::string& hash, double rate) {
  PointRecord r;
  r.json = json.dump();
  r.hash = hash;
  r.point.phi = json["phi"].get<double>();
  r.point.a_over_L = 0.068;
  r.settings.shear_rate = rate;
  r.settings.fluid_viscosity = kEtaF;
  return r;
}

void store_run(ResultsStore& store, std::int64_t campaign, const PointRecord& point,
               const StressSeries& series) {
  store.add_points(campaign, {point});
  RunStart start;
  start.point_hash = point.hash;
  start.campaign_id = campaign;
  const auto id = store.begin_run(start);
  ASSERT_TRUE(id.has_value());
  PointResult result;
  result.eta_r = 1;
  result.n_samples = static_cast<std::int64_t>(series.samples.size());
  store.finish_run(*id, series, result, {100, 1.0, "test"});
}

class ProtocolCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    auto store = ResultsStore::open(db);
    std::mt19937 rng(2024);
    const auto osc = store.upsert_campaign("osc", "{}");
    const double amplitudes[] = {0.01, 0.1, 1, 3};
    for (int k = 0; k < 4; ++k)
      store_run(store, osc,
                record({{"phi", 0.5}, {"protocol", "oscillatory"},
                        {"strain_amplitude", amplitudes[k]}, {"cycles", 6}},
                       fmt::format("a0{}", k), kOmega),
                oscillation(amplitudes[k], rng));
    const auto rev = store.upsert_campaign("rev", "{}");
    for (int k = 0; k < 2; ++k)
      store_run(store, rev,
                record({{"phi", 0.5}, {"protocol", "reversal"}, {"reversal_strain", kGamma1},
                        {"strain", 5}, {"replica", k}, {"seed", 10 + k}},
                       fmt::format("b0{}", k), kRate),
                reversal(rng));
  }
  TempDir tmp;
  std::string db = tmp.file("p.db");
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// stdout to `out`, stderr to `out`.err; the exit status.
int run(const std::string& args, const std::string& out) {
  const std::string command =
      fmt::format("'{}' {} > '{}' 2> '{}.err'", RHEO_BINARY, args, out, out);
  return WEXITSTATUS(std::system(command.c_str()));
}

TEST_F(ProtocolCommands, FlowCurveReportsTheAmplitudeSweep) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("osc.json");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign osc --json", db), out), 0)
      << read(out + ".err");
  const auto j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["protocol"], "oscillatory");
  ASSERT_EQ(j["sweeps"].size(), 1u);
  const auto& sweep = j["sweeps"][0];
  EXPECT_EQ(sweep["kind"], "amplitude");
  ASSERT_EQ(sweep["rows"].size(), 4u);
  for (const auto& r : sweep["rows"]) {
    const double g0 = r["strain_amplitude"].get<double>();
    // Noise 1e-4 of the peak: G'' to 1e-3 relative, G' to 1e-3 of |G*|.
    EXPECT_NEAR(r["loss_modulus"]["mean"].get<double>(), kEta0 + 0.75 * kB * g0 * g0,
                1e-3 * (kEta0 + kB * g0 * g0));
    EXPECT_NEAR(r["storage_modulus"]["mean"].get<double>(), kG, 1e-3 * (kEta0 + kB * g0 * g0));
  }
  // 0.1: +0.15 %, within 5 %; 1: +15 %, out.
  EXPECT_DOUBLE_EQ(sweep["linear_limit"]["strain_amplitude"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(sweep["linear_limit"]["departure_amplitude"].get<double>(), 1);
  EXPECT_NEAR(sweep["linear_limit"]["departure"].get<double>(), 0.75 / kEta0, 1e-3);

  const std::string text = tmp.file("osc.txt");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign osc", db), text), 0);
  EXPECT_NE(read(text).find("oscillatory amplitude sweep, phi = 0.5, omega = 0.1"),
            std::string::npos) << read(text);
  EXPECT_NE(read(text).find("up to gamma_0 = 0.1; at 1 it is +15.0 %"), std::string::npos)
      << read(text);

  // Protocols mixed, or --csv: refused, the field named.
  EXPECT_EQ(run(fmt::format("flow-curve --db '{}'", db), text), 2);
  EXPECT_NE(read(text + ".err").find("--where = : the selected points mix protocols "
                                     "(oscillatory, reversal)"),
            std::string::npos) << read(text + ".err");
  EXPECT_EQ(run(fmt::format("flow-curve --db '{}' --campaign osc --csv '{}'", db,
                            tmp.file("x.csv")), text), 2);
  EXPECT_NE(read(text + ".err").find("--csv"), std::string::npos);
}

TEST_F(ProtocolCommands, FlowCurveCombinesReversalReplicas) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("rev.json");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign rev --json", db), out), 0)
      << read(out + ".err");
  const auto j = nlohmann::json::parse(read(out));
  ASSERT_EQ(j["reversals"].size(), 1u) << j.dump(1);
  const auto& r = j["reversals"][0];
  EXPECT_EQ(r["n_replicas"], 2);
  EXPECT_NEAR(r["forward_eta_r"]["mean"].get<double>(), 10, 0.01);  // 0.02 noise, ~100 samples
  // The dip's bottom is 4 + 18.75 (g - 0.5)^2: noise 0.02 moves the raw minimum by < 0.1.
  EXPECT_NEAR(r["minimum_strain"]["mean"].get<double>(), 0.5, 0.1);
  EXPECT_NEAR(r["minimum"]["mean"].get<double>(), 4, 0.1);
  // Slope 3.7 per strain at the threshold: noise moves the crossing by ~0.01.
  EXPECT_NEAR(r["recovery_strain"]["mean"].get<double>(), 0.5 + 0.4 * std::sqrt(2 * std::log(6)),
              0.05);
  EXPECT_LT(std::abs(r["plateau_difference_sigmas"].get<double>()), 4);
}

TEST_F(ProtocolCommands, SeriesPrintsCyclesAndValidatesTheCycle) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("series.txt");
  ASSERT_EQ(run(fmt::format("series --db '{}' --point a02", db), out), 0) << read(out + ".err");
  EXPECT_NE(read(out).find("6 whole cycles"), std::string::npos) << read(out);
  // eta0 + 3/4 b gamma_0^2 = 5.75 at gamma_0 = 1, to the 1e-4 noise.
  EXPECT_NE(read(out).find("G''/(eta_f w) = 5.7499"), std::string::npos) << read(out);
  EXPECT_EQ(run(fmt::format("series --db '{}' --point a02 --cycle 6", db), out), 2);
  EXPECT_NE(read(out + ".err").find("--cycle = 6: not a whole cycle of the series (whole "
                                    "cycles: 0 to 5)"),
            std::string::npos) << read(out + ".err");
  EXPECT_EQ(run(fmt::format("series --db '{}' --point b00 --cycle 1", db), out), 2);
  EXPECT_NE(read(out + ".err").find("only oscillatory points have cycles"), std::string::npos);
  ASSERT_EQ(run(fmt::format("series --db '{}' --point b00", db), out), 0) << read(out + ".err");
  EXPECT_NE(read(out).find("minimum eta_r = "), std::string::npos) << read(out);

  if (!analysis::gnuplot_available()) GTEST_SKIP() << "no gnuplot: figures not checked";
  ASSERT_EQ(run(fmt::format("series --db '{}' --point a02 --cycle 3 --plot '{}'", db,
                            tmp.file("l.png")), out), 0) << read(out + ".err");
  EXPECT_GT(fs::file_size(tmp / "l.png"), 0u);
  ASSERT_EQ(run(fmt::format("series --db '{}' --point b01 --plot '{}'", db, tmp.file("r.png")),
                out), 0) << read(out + ".err");
  EXPECT_GT(fs::file_size(tmp / "r.png"), 0u);
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign osc --plot '{}'", db,
                            tmp.file("m.png")), out), 0) << read(out + ".err");
  EXPECT_GT(fs::file_size(tmp / "m.png"), 0u);
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign rev --plot '{}'", db,
                            tmp.file("v.svg")), out), 0) << read(out + ".err");
  EXPECT_GT(fs::file_size(tmp / "v.svg"), 0u);
}

}  // namespace
}  // namespace rheo
