#pragma once
// CLI11 checks for flags that take a real number. CLI::Range, CLI::PositiveNumber and
// CLI::NonNegativeNumber let NaN through (every comparison with NaN is false) and print their bounds
// with %f (DBL_MAX in 310 digits); these refuse NaN and Inf and print numbers with %g.
#include <CLI/CLI.hpp>

namespace strata::app {

// A finite number in [lo, hi], or [lo, hi) when hi_open: "--ert-transmittance: must be a finite
// number in [0, 1), got nan".
CLI::Validator finite_in(double lo, double hi, bool hi_open = false);
CLI::Validator finite_positive();      // > 0
CLI::Validator finite_non_negative();  // >= 0

}  // namespace strata::app
