#pragma once
// Numbers as the trajectory's messages and CSV print them. Private to src/trajectory.

#include <cstdio>
#include <string>

namespace tippick {

/// `value` printed with the printf `format` (one double conversion), never as "-0...".
inline std::string FixedText(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  std::string text = buffer;
  // A tiny negative value prints as "-0.000..."; playback tools and diffs want "0.000...".
  if (text[0] == '-' && text.find_first_not_of("0.", 1) == std::string::npos) text.erase(0, 1);
  return text;
}

}  // namespace tippick
