#include "analysis/value_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rheo::analysis {

std::string format_with_error(double value, double error, int fallback_digits) {
  if (!std::isfinite(value)) return fmt::format("{}", value);
  if (!std::isfinite(error) || !(error > 0)) return fmt::format("{:.{}g}", value, fallback_digits);
  // Decimal places that keep two significant digits of the error.
  const int magnitude = static_cast<int>(std::floor(std::log10(error)));
  const int decimals = std::clamp(1 - magnitude, 0, 12);
  if (std::abs(value) >= 1e6 || (std::abs(value) < 1e-4 && value != 0) || magnitude < -10) {
    return fmt::format("{:.2e} ± {:.1e}", value, error);
  }
  return fmt::format("{:.{}f} ± {:.{}f}", value, decimals, error, decimals);
}

}  // namespace rheo::analysis
