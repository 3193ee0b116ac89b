#include "tippick/hardware/event_log.h"

#include <cstdio>
#include <string>
#include <utility>

namespace tippick {
namespace {

const char* AccessName(iquart::Access access) {
  switch (access) {
    case iquart::Access::kGet:
      return "get";
    case iquart::Access::kSet:
      return "set";
    case iquart::Access::kSave:
      return "save";
    case iquart::Access::kReply:
      return "reply";
  }
  return "?";
}

std::string Hex(const std::vector<std::uint8_t>& bytes) {
  static const char kDigits[] = "0123456789abcdef";
  std::string text;
  text.reserve(3 * bytes.size());
  for (const std::uint8_t b : bytes) {
    if (!text.empty()) text += ' ';
    text += kDigits[b >> 4];
    text += kDigits[b & 0x0F];
  }
  return text;
}

}  // namespace

EventLog::EventLog(std::ostream* out, Clock clock)
    : out_(out), clock_(std::move(clock)), start_(clock_()) {
  if (out_) *out_ << "time_s,direction,module,type,sub,access,value,raw_hex\n";
}

void EventLog::Record(LogDirection direction, const iquart::Message& message) {
  if (!out_) return;
  char head[160];
  std::snprintf(head, sizeof head, "%.6f,%s,%d,%d,%d,%s,", clock_() - start_,
                direction == LogDirection::kTx ? "tx" : "rx", message.obj_id, message.type,
                message.sub_id, AccessName(message.access));
  *out_ << head;
  if (const std::optional<float> value = iquart::ReadFloat(message)) {
    char number[40];
    std::snprintf(number, sizeof number, "%.9g", static_cast<double>(*value));
    *out_ << number;
  }
  *out_ << ',' << Hex(iquart::Encode(message)) << '\n';
}

void EventLog::RecordBad(const std::vector<std::uint8_t>& raw, std::uint64_t bad_frames) {
  if (!out_) return;
  char head[96];
  std::snprintf(head, sizeof head, "%.6f,bad,,,,,%llu,", clock_() - start_,
                static_cast<unsigned long long>(bad_frames));
  *out_ << head << Hex(raw) << '\n';
}

}  // namespace tippick
