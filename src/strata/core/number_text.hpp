#pragma once
// Numbers in messages as a person writes them: 6 significant digits, no trailing zeros, an exponent
// where that reads better (printf's %g): 0.5, 1e-09, 1e+30. Not std::to_string, whose %f prints
// 1e-9 as 0.000000 and DBL_MAX in 310 digits.
#include <cstdio>
#include <string>

namespace strata {

inline std::string number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// "[0, -1e+30, 0]": a vector's numbers as above.
template <class Vector>
std::string vector_text(const Vector& v) {
  std::string text = "[";
  for (int i = 0; i < int(v.length()); ++i) text += (i ? ", " : "") + number_text(double(v[i]));
  return text + "]";
}

}  // namespace strata
