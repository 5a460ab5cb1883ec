#include "analysis/fit_data_from_table.h"

namespace rheo::analysis {
namespace {

template <class Pick>
FitData build(const std::vector<FlowCurveRow>& rows, bool include_flagged, Pick pick) {
  FitData d;
  for (const FlowCurveRow& r : rows) {
    const auto [x, y, sigma] = pick(r);
    d.x.push_back(x);
    d.y.push_back(y);
    d.sigma.push_back(sigma);
    // error_uncertain rows stay in: their errors were inflated (uncertain_error.h).
    d.exclusion.push_back(include_flagged ? std::string()
                                          : to_string(fit_exclusion_flags(r.flags)));
  }
  return d;
}

struct Triple {
  double x, y, sigma;
};

}  // namespace

FitData viscosity_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged) {
  return build(rows, include_flagged, [](const FlowCurveRow& r) {
    return Triple{r.phi, r.quantities.eta_r.mean, r.quantities.eta_r.std_error};
  });
}

namespace {

const MeanWithError& viscous_number(const FlowCurveRow& r, NormalStress normal) {
  return normal == NormalStress::kYY ? r.quantities.viscous_number_yy
                                     : r.quantities.viscous_number;
}
const MeanWithError& friction(const FlowCurveRow& r, NormalStress normal) {
  return normal == NormalStress::kYY ? r.quantities.mu_yy : r.quantities.mu_m;
}

}  // namespace

FitData volume_fraction_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged,
                                 NormalStress normal) {
  return build(rows, include_flagged, [normal](const FlowCurveRow& r) {
    const MeanWithError& j = viscous_number(r, normal);
    return Triple{r.phi, j.mean, j.std_error};
  });
}

FitData friction_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged,
                          NormalStress normal) {
  FitData d = build(rows, include_flagged, [normal](const FlowCurveRow& r) {
    const MeanWithError& j = viscous_number(r, normal);
    const MeanWithError& mu = friction(r, normal);
    return Triple{j.mean, mu.mean, mu.std_error};
  });
  for (const FlowCurveRow& r : rows) d.x_sigma.push_back(viscous_number(r, normal).std_error);
  return d;
}

FitData phi_of_j_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged) {
  return build(rows, include_flagged, [](const FlowCurveRow& r) {
    return Triple{r.target, r.quantities.volume_fraction.mean,
                  r.quantities.volume_fraction.std_error};
  });
}

}  // namespace rheo::analysis
