// Issue 20 as a fixture from stored series: the seed's strain-3 protocol at N ~ 200, three
// replicas at phi = 0.45, 0.50, 0.55. Four of the nine runs have correlation strains of
// 0.2-0.3 and 4-8 independent samples after MSER cuts at strain 1.0-1.3: three only have
// an unresolved autocorrelation time, one also drifts (injected). A fourth phi, 0.58, has a
// true transient in all three replicas. The series are deterministic AR(1) processes
// (synthetic_stress.h), analysed and stored as the runner does (summarise_run, finish_run),
// then `rheo-campaign flow-curve` reads the store: the three points are fitted by default,
// the drifting replica is left out of its point, the transient point is left out of the fit.
// A store written before error_uncertain existed (every doubt under no_plateau) gives the
// same flow curve.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "temp_dir.h"
#include "analysis/quality_flags.h"
#include "analysis/viscosity_fits.h"
#include "run/run_summary.h"
#include "store/results_store.h"
#include "synthetic_stress.h"

namespace rheo {
namespace {
using test_support::TempDir;

namespace fs = std::filesystem;
using testing::SyntheticRun;

constexpr double kShearRate = 0.01, kEtaF = 0.1;
constexpr double kPhiJ = 0.63;  // the curve the means come from: eta_r = (1 - phi/phi_J)^-2

double maron_pierce_mean(double phi) { return std::pow(1 - phi / kPhiJ, -2); }

enum class Kind { kClean, kUncertain, kDrift, kTransient };

struct FixtureRun {
  double phi;
  int replica;
  Kind kind;
  std::uint64_t seed;  // chosen so that each run is of its kind (checked below)
};

const std::vector<FixtureRun> kRuns = {
    {0.45, 0, Kind::kClean, 1},       {0.45, 1, Kind::kClean, 2},
    {0.45, 2, Kind::kUncertain, 80},  {0.50, 0, Kind::kUncertain, 118},
    {0.50, 1, Kind::kUncertain, 243}, {0.50, 2, Kind::kClean, 3},
    {0.55, 0, Kind::kClean, 4},       {0.55, 1, Kind::kClean, 5},
    {0.55, 2, Kind::kDrift, 4},       {0.58, 0, Kind::kTransient, 1},
    {0.58, 1, Kind::kTransient, 2},   {0.58, 2, Kind::kTransient, 3},
};

StressSeries fixture_series(const FixtureRun& r) {
  SyntheticRun s;
  s.mean = maron_pierce_mean(r.phi);
  s.seed = r.seed;
  s.transient = 2.0;  // a start-up overshoot of 2x the plateau, decaying over 0.35 strain
  s.decay = 0.35;
  switch (r.kind) {
    case Kind::kClean: s.correlation_strain = 0.05; break;
    case Kind::kUncertain: s.correlation_strain = 0.25; break;
    case Kind::kDrift:  // a plateau still rising by 30 % per strain unit
      s.correlation_strain = 0.25;
      s.drift = 0.3;
      break;
    case Kind::kTransient:  // a slow start-up: 1.5x the plateau decaying over 1.5 strain
      s.transient = 1.5;
      s.decay = 1.5;
      break;
  }
  return testing::synthetic_stress_series(s, kShearRate, kEtaF);
}

PointRecord fixture_point(const FixtureRun& r) {
  PointRecord record;
  record.json = fmt::format(R"({{"mu":0.1,"phi":{},"replica":{},"seed":{},"strain":3}})", r.phi,
                            r.replica, 1000 + r.replica);
  record.hash = fmt::format("{:02d}{:02d}{:012x}", static_cast<int>(std::lround(r.phi * 100)),
                            r.replica, r.seed);
  DimensionlessPoint& p = record.point;
  p.phi = r.phi;
  p.replica = r.replica;
  p.seed = 1000 + r.replica;
  p.a_over_L = 0.068;  // none of the other flags is raised
  p.stokes_number = 0.01;
  p.stiffness_number = 1e-5;
  p.mu = 0.1;
  p.strain = 3;
  record.settings.shear_rate = kShearRate;
  record.settings.fluid_viscosity = kEtaF;
  record.settings.realised_a_over_L = 0.068;
  record.settings.timestep = 1e-3;
  return record;
}

// What summarise_run wrote before error_uncertain existed: every doubt under no_plateau,
// the reasons in one list, no error_uncertain keys.
PointResult as_stored_before_error_uncertain(PointResult result) {
  nlohmann::json j = nlohmann::json::parse(result.analysis_json);
  nlohmann::json& ss = j["steady_state"];
  std::string reasons = ss["no_plateau_reason"].get<std::string>();
  const std::string uncertain = ss["error_uncertain_reason"].get<std::string>();
  if (!uncertain.empty()) reasons += (reasons.empty() ? "" : "; ") + uncertain;
  ss["no_plateau"] = ss["no_plateau"].get<bool>() || ss["error_uncertain"].get<bool>();
  ss["no_plateau_reason"] = reasons;
  ss.erase("error_uncertain");
  ss.erase("error_uncertain_reason");
  result.analysis_json = j.dump();
  auto flags = analysis::parse_quality_flags(result.quality_flags);
  if (flags.erase(analysis::QualityFlag::kErrorUncertain))
    flags.insert(analysis::QualityFlag::kNoPlateau);
  result.quality_flags = analysis::to_string(flags);
  return result;
}

std::string hash_of(const FixtureRun& r) { return fixture_point(r).hash; }

// Stores the fixture's runs (optionally as an old store) and returns flow-curve's JSON.
nlohmann::json flow_curve_json(const TempDir& tmp, const std::string& name, bool old_store) {
  const std::string db = (tmp / (name + ".db")).string();
  {
    auto store = ResultsStore::open(db);
    const auto campaign = store.upsert_campaign("seed3", "{}");
    std::vector<PointRecord> points;
    for (const FixtureRun& r : kRuns) points.push_back(fixture_point(r));
    store.add_points(campaign, points);
    for (std::size_t k = 0; k < kRuns.size(); ++k) {
      RunStart start;
      start.point_hash = points[k].hash;
      start.campaign_id = campaign;
      const auto run_id = store.begin_run(start);
      if (!run_id) throw std::runtime_error("could not start run " + points[k].hash);
      const StressSeries series = fixture_series(kRuns[k]);
      PointResult result = summarise_run(series, points[k].point, points[k].settings, {});
      if (old_store) result = as_stored_before_error_uncertain(result);
      store.finish_run(*run_id, series, result, {3000, 1.0, "fixture"});
    }
  }
  const std::string out = (tmp / (name + ".json")).string();
  const std::string err = (tmp / (name + ".err")).string();
  const std::string command = fmt::format("'{}' flow-curve --db '{}' --campaign seed3 --json "
                                          "> '{}' 2> '{}'", RHEO_BINARY, db, out, err);
  if (!fs::exists(RHEO_BINARY)) throw std::runtime_error("build rheo-campaign first");
  if (std::system(command.c_str()) != 0) {
    std::ifstream e(err);
    std::stringstream text;
    text << e.rdbuf();
    throw std::runtime_error("flow-curve failed: " + text.str());
  }
  std::ifstream in(out);
  nlohmann::json j = nlohmann::json::parse(in);
  j["db_path"] = db;
  return j;
}

TEST(SeedProtocolFlags, EachFixtureRunIsOfItsKind) {
  for (const FixtureRun& r : kRuns) {
    const PointRecord p = fixture_point(r);
    const PointResult result = summarise_run(fixture_series(r), p.point, p.settings, {});
    const nlohmann::json ss = nlohmann::json::parse(result.analysis_json)["steady_state"];
    const double cut = ss["cut_strain"], n_eff = ss["n_effective"];
    const double correlation = ss["correlation_strain"];
    const std::string biased = ss["no_plateau_reason"], uncertain = ss["error_uncertain_reason"];
    SCOPED_TRACE(fmt::format("phi {} replica {}: cut {:.3f}, n_eff {:.2f}, correlation strain "
                             "{:.3f}, no plateau [{}], error uncertain [{}]", r.phi, r.replica,
                             cut, n_eff, correlation, biased, uncertain));
    EXPECT_GE(cut, 1.0);
    EXPECT_LE(cut, 1.5);
    switch (r.kind) {
      case Kind::kClean:
        EXPECT_EQ(result.quality_flags, "");
        break;
      case Kind::kUncertain:  // the issue's three: only the correlation time unresolved
        EXPECT_EQ(result.quality_flags, "error_uncertain");
        EXPECT_EQ(uncertain, "autocorrelation time unresolved");
        EXPECT_GE(cut, 1.1);
        EXPECT_GE(n_eff, 5.0);
        EXPECT_LE(n_eff, 8.0);
        EXPECT_GE(correlation, 0.2);
        EXPECT_LE(correlation, 0.3);
        break;
      case Kind::kDrift:  // the issue's fourth: "fewer than 5 independent samples; drift"
        EXPECT_EQ(result.quality_flags, "no_plateau,error_uncertain");
        EXPECT_EQ(biased, "significant drift");
        EXPECT_NE(uncertain.find("fewer than 5 independent samples"), std::string::npos);
        break;
      case Kind::kTransient:
        EXPECT_NE(result.quality_flags.find("no_plateau"), std::string::npos);
        EXPECT_EQ(biased, "significant drift");
        break;
    }
  }
}

void expect_seed_protocol_curve(const nlohmann::json& out) {
  const nlohmann::json& rows = out["rows"];
  ASSERT_EQ(rows.size(), 4u) << out.dump(2);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(rows[k].dump());
    // Replicas decide: the uncertain replicas no longer flag their points ...
    EXPECT_TRUE(rows[k]["flags"].empty());
    // ... and the means agree with the curve they come from (3 standard errors: one in 370
    // per point for a Gaussian; the fixture is fixed, so this is a check of the fixture).
    const double truth = maron_pierce_mean(rows[k]["phi"]);
    EXPECT_LT(std::abs(rows[k]["eta_r"]["mean"].get<double>() - truth),
              3 * rows[k]["eta_r"]["std_error"].get<double>());
  }
  // phi = 0.45: one uncertain replica of three, its error inflated, noted.
  ASSERT_EQ(rows[0]["inflated"].size(), 1u);
  EXPECT_EQ(rows[0]["inflated"][0]["point"], hash_of(kRuns[2]));
  EXPECT_GT(rows[0]["inflated"][0]["error_factor"].get<double>(), 1.4);
  EXPECT_EQ(rows[0]["n_replicas"], 3);
  // phi = 0.55: the drifting replica is left out of the mean, with a note; two remain.
  EXPECT_EQ(rows[2]["n_replicas"], 2);
  ASSERT_EQ(rows[2]["left_out"].size(), 1u);
  EXPECT_EQ(rows[2]["left_out"][0]["point"], hash_of(kRuns[8]));
  EXPECT_EQ(rows[2]["left_out"][0]["reason"], "no_plateau (significant drift)");
  EXPECT_EQ(rows[2]["points"].size(), 3u);
  // phi = 0.58: a true transient in every replica: flagged as before.
  EXPECT_EQ(rows[3]["flags"], nlohmann::json::array({"no_plateau"}));
  EXPECT_TRUE(rows[3]["left_out"].empty());

  const nlohmann::json& fit = out["fits"][0];
  EXPECT_EQ(fit["model"], "maron-pierce");
  ASSERT_TRUE(fit["converged"].get<bool>()) << fit.dump(2);
  EXPECT_EQ(fit["used"].size(), 3u);  // the three points, by default
  ASSERT_EQ(fit["excluded"].size(), 1u);
  EXPECT_EQ(fit["excluded"][0]["point"], hash_of(kRuns[9]));
  EXPECT_EQ(fit["excluded"][0]["reason"], "flagged: no_plateau");
  const double phi_j = fit["parameters"]["phi_J"]["value"];
  const double phi_j_error = fit["parameters"]["phi_J"]["std_error"];
  EXPECT_LT(std::abs(phi_j - kPhiJ), 3 * phi_j_error) << phi_j << " +- " << phi_j_error;
}

TEST(SeedProtocolFlags, ThreePointsAreFittedByDefault) {
  TempDir tmp;
  const nlohmann::json out = flow_curve_json(tmp, "new", false);
  expect_seed_protocol_curve(out);
  // The record: the left-out replica is unused in fit_points, with the reason.
  auto store = ResultsStore::open_read_only(out["db_path"].get<std::string>());
  const auto row = store.query("SELECT used, reason FROM fit_points WHERE point_hash = '" +
                               hash_of(kRuns[8]) + "'");
  ASSERT_EQ(row.rows.size(), 1u);
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][0]), 0);
  EXPECT_EQ(std::get<std::string>(row.rows[0][1]),
            "left out of the point's mean: no_plateau (significant drift)");
}

TEST(SeedProtocolFlags, AStoreWrittenBeforeErrorUncertainGivesTheSameCurve) {
  TempDir tmp;
  const nlohmann::json now = flow_curve_json(tmp, "new", false);
  const nlohmann::json old = flow_curve_json(tmp, "old", true);
  expect_seed_protocol_curve(old);
  ASSERT_EQ(old["rows"].size(), now["rows"].size());
  for (std::size_t k = 0; k < now["rows"].size(); ++k) {
    EXPECT_EQ(old["rows"][k]["flags"], now["rows"][k]["flags"]);
    EXPECT_EQ(old["rows"][k]["eta_r"], now["rows"][k]["eta_r"]);
    EXPECT_EQ(old["rows"][k]["left_out"], now["rows"][k]["left_out"]);
  }
  EXPECT_EQ(old["fits"][0]["parameters"], now["fits"][0]["parameters"]);
}

}  // namespace
}  // namespace rheo
