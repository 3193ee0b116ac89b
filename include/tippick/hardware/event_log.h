#pragma once
/// The driver's event log: one CSV line per message sent or received and per read that
/// held bad frames (docs/hardware.md, "The event log").
///
/// Columns: time_s (monotonic seconds since the log began, %.6f), direction (tx, rx or
/// bad), module, type, sub, access (get, set, save, reply), value (the float a 4-byte
/// message carries, %.9g, else empty; on a bad line the number of bad frames), raw_hex
/// (the frame; on a bad line every byte of that read).

#include <cstdint>
#include <ostream>
#include <vector>

#include "tippick/hardware/clock.h"
#include "tippick/hardware/iquart.h"

namespace tippick {

/// Which way a logged message went.
enum class LogDirection { kTx, kRx };

/// Writes the log to a stream the caller owns and keeps alive; a null stream logs nothing.
class EventLog {
 public:
  /// Writes the header line; time 0 is now on `clock`.
  EventLog(std::ostream* out, Clock clock);
  /// A message sent (kTx) or decoded (kRx).
  void Record(LogDirection direction, const iquart::Message& message);
  /// A read whose bytes held `bad_frames` frames the decoder refused.
  void RecordBad(const std::vector<std::uint8_t>& raw, std::uint64_t bad_frames);

 private:
  std::ostream* out_;
  Clock clock_;
  double start_;
};

}  // namespace tippick
