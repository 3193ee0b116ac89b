#pragma once
/// The monotonic clock the driver reads, injectable so that tests run in simulated time.

#include <functional>

namespace tippick {

/// Monotonic seconds from an arbitrary origin; never goes back.
using Clock = std::function<double()>;

/// std::chrono::steady_clock in seconds.
Clock SteadyClock();

}  // namespace tippick
