#include "tippick/hardware/iquart.h"

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tippick::iquart {
namespace {

constexpr std::uint16_t kCrcPolynomial = 0x1021;
constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::array<std::uint16_t, 256> MakeCrcTable() {
  std::array<std::uint16_t, 256> table{};
  for (int byte = 0; byte < 256; ++byte) {
    std::uint16_t crc = static_cast<std::uint16_t>(byte << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ kCrcPolynomial : crc << 1);
    }
    table[static_cast<std::size_t>(byte)] = crc;
  }
  return table;
}

constexpr std::array<std::uint16_t, 256> kCrcTable = MakeCrcTable();

Message WithFloat(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id, Access access,
                  float value) {
  static_assert(sizeof(float) == 4, "IQUART floats are IEEE-754 single precision");
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  Message message{type, sub_id, obj_id, access, {}};
  for (int i = 0; i < 4; ++i) message.data.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  return message;
}

}  // namespace

bool operator==(const Message& a, const Message& b) {
  return a.type == b.type && a.sub_id == b.sub_id && a.obj_id == b.obj_id && a.access == b.access &&
         a.data == b.data;
}

std::uint16_t Crc16(const std::uint8_t* bytes, std::size_t size) {
  std::uint16_t crc = kCrcInit;
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ bytes[i]) & 0xFF]);
  }
  return crc;
}

std::vector<std::uint8_t> Encode(const Message& message) {
  if (message.obj_id > kMaxObjId) {
    throw std::invalid_argument("IQUART: obj_id must be 0 to 63, got " +
                                std::to_string(message.obj_id));
  }
  if (message.data.size() > kMaxDataBytes) {
    throw std::invalid_argument("IQUART: a payload holds at most 59 bytes, got " +
                                std::to_string(message.data.size() + 2));
  }
  std::vector<std::uint8_t> frame;
  frame.reserve(message.data.size() + 2 + kFrameOverhead);
  frame.push_back(kStartByte);
  frame.push_back(static_cast<std::uint8_t>(message.data.size() + 2));
  frame.push_back(message.type);
  frame.push_back(message.sub_id);
  frame.push_back(
      static_cast<std::uint8_t>(message.obj_id << 2 | static_cast<std::uint8_t>(message.access)));
  frame.insert(frame.end(), message.data.begin(), message.data.end());
  const std::uint16_t crc = Crc16(frame.data() + 1, frame.size() - 1);
  frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  return frame;
}

Message FloatSet(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id, float value) {
  return WithFloat(type, sub_id, obj_id, Access::kSet, value);
}

Message FloatReply(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id, float value) {
  return WithFloat(type, sub_id, obj_id, Access::kReply, value);
}

Message Get(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id) {
  return Message{type, sub_id, obj_id, Access::kGet, {}};
}

Message Command(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id) {
  return Message{type, sub_id, obj_id, Access::kSet, {}};
}

std::optional<float> ReadFloat(const Message& message) {
  if (message.data.size() != 4) return std::nullopt;
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i)
    bits |= static_cast<std::uint32_t>(message.data[static_cast<std::size_t>(i)]) << (8 * i);
  float value = 0.0f;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

void Decoder::Feed(const std::uint8_t* bytes, std::size_t size) {
  // One frame at most is ever buffered: each byte is appended, then every complete
  // frame at the front is taken off, so the buffer stays below a packet's size.
  for (std::size_t i = 0; i < size; ++i) {
    if (buffer_.empty() && bytes[i] != kStartByte) {
      ++discarded_bytes_;
      continue;
    }
    buffer_.push_back(bytes[i]);
    Parse();
  }
}

void Decoder::Parse() {
  while (!buffer_.empty()) {
    std::size_t drop = 0;  // bytes to discard from the front, then hunt again
    bool whole = false;    // the frame at the front is complete and good
    if (buffer_.size() < 2) return;
    const std::size_t len = buffer_[1];
    if (len > kMaxPayloadBytes) {
      ++bad_frames_;
      drop = 1;
    } else {
      const std::size_t frame_size = len + kFrameOverhead;
      if (buffer_.size() < frame_size) return;  // wait for the rest
      const std::uint16_t crc = Crc16(buffer_.data() + 1, len + 2);
      const std::uint16_t sent =
          static_cast<std::uint16_t>(buffer_[frame_size - 2] | buffer_[frame_size - 1] << 8);
      if (crc != sent) {
        ++bad_frames_;
        drop = 1;
      } else if (len < 2) {
        ++bad_frames_;  // valid, but no room for sub_id and obj_id/access
        drop = frame_size;
      } else {
        whole = true;
        drop = frame_size;
      }
    }
    if (whole) {
      Message message;
      message.type = buffer_[2];
      message.sub_id = buffer_[3];
      message.obj_id = static_cast<std::uint8_t>(buffer_[4] >> 2);
      message.access = static_cast<Access>(buffer_[4] & 0x03);
      message.data.assign(buffer_.begin() + 5,
                          buffer_.begin() + static_cast<std::ptrdiff_t>(drop - 2));
      ++good_frames_;
      if (queue_.size() == kMaxQueued) {
        queue_.pop_front();
        ++dropped_messages_;
      }
      queue_.push_back(std::move(message));
    } else {
      discarded_bytes_ += drop;
    }
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(drop));
    // Hunt the next start byte in what is left.
    std::size_t next = 0;
    while (next < buffer_.size() && buffer_[next] != kStartByte) ++next;
    discarded_bytes_ += next;
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(next));
  }
}

std::optional<Message> Decoder::Next() {
  if (queue_.empty()) return std::nullopt;
  Message message = std::move(queue_.front());
  queue_.pop_front();
  return message;
}

}  // namespace tippick::iquart
