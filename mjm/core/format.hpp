// Numbers in messages: shortest readable form with a given number of significant digits.
#pragma once

#include <sstream>
#include <string>

namespace mjm {

inline std::string FormatNumber(double v, int significant = 6) {
  std::ostringstream s;
  s.precision(significant);
  s << v;
  return s.str();
}

}  // namespace mjm
