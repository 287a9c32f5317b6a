#include "number_flags.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <strata/core/number_text.hpp>

namespace strata::app {

namespace {

constexpr double kHuge = std::numeric_limits<double>::max();

// `shown` says the allowed values in messages and --help: "> 0", "in [0, 1)".
CLI::Validator finite_number(double lo, bool lo_open, double hi, bool hi_open, const std::string& shown) {
  auto check = [=](std::string& text) -> std::string {
    double x = 0.0;
    if (!CLI::detail::lexical_cast(text, x)) return "expected a number, got " + text;
    bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    return ok ? std::string() : "must be a finite number " + shown + ", got " + text;
  };
  return CLI::Validator(check, "NUMBER " + shown);
}

}  // namespace

CLI::Validator finite_in(double lo, double hi, bool hi_open) {
  return finite_number(lo, false, hi, hi_open, "in [" + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]"));
}

CLI::Validator finite_positive() { return finite_number(0.0, true, kHuge, false, "> 0"); }

CLI::Validator finite_non_negative() { return finite_number(0.0, false, kHuge, false, ">= 0"); }

}  // namespace strata::app
