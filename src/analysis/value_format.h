#pragma once
// "0.6321 ± 0.0043": a value rounded to the precision of its error (two significant digits).
#include <string>

namespace rheo::analysis {

// A non-finite or non-positive error gives the value alone, with `fallback_digits`
// significant digits.
std::string format_with_error(double value, double error, int fallback_digits = 4);

}  // namespace rheo::analysis
