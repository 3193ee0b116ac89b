#pragma once
// Numbers in messages and benchmark properties. Private to src/planning.

#include <cstdio>
#include <string>

namespace tippick {

/// v with `digits` significant digits (printf %.Ng), never "-0".
inline std::string NumberText(double v, int digits) {
  if (v == 0.0) v = 0.0;
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

}  // namespace tippick
