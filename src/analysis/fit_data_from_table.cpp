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

FitData volume_fraction_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged) {
  return build(rows, include_flagged, [](const FlowCurveRow& r) {
    return Triple{r.phi, r.quantities.viscous_number.mean, r.quantities.viscous_number.std_error};
  });
}

FitData friction_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged) {
  FitData d = build(rows, include_flagged, [](const FlowCurveRow& r) {
    return Triple{r.quantities.viscous_number.mean, r.quantities.mu_m.mean,
                  r.quantities.mu_m.std_error};
  });
  for (const FlowCurveRow& r : rows) d.x_sigma.push_back(r.quantities.viscous_number.std_error);
  return d;
}

}  // namespace rheo::analysis
