#include "tippick/hardware/clock.h"

#include <chrono>

namespace tippick {

Clock SteadyClock() {
  return [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
}

}  // namespace tippick
