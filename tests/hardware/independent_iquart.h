#pragma once
// A second IQUART implementation for the tests, written from the protocol facts
// (docs/hardware.md) without the library's code: a bit-serial CRC, an encoder and a
// parser of a clean stream of frames. The library's table-driven CRC, encoder and
// resynchronising decoder are checked against it.

#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace tippick::independent {

// CRC-16/CCITT-FALSE one bit at a time, as a shift register: the bit leaving the top,
// xor the incoming data bit, decides whether the polynomial 0x1021 is added.
inline std::uint16_t BitwiseCrc(const std::uint8_t* bytes, std::size_t size) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < size; ++i) {
    for (int bit = 7; bit >= 0; --bit) {
      const bool top = (crc & 0x8000) != 0;
      const bool in = ((bytes[i] >> bit) & 1) != 0;
      crc = static_cast<std::uint16_t>(crc << 1);
      if (top != in) crc ^= 0x1021;
    }
  }
  return crc;
}

// One standard message as plain numbers.
struct Frame {
  int type = 0, sub_id = 0, obj_id = 0, access = 0;
  std::vector<std::uint8_t> data;
  bool operator==(const Frame& o) const {
    return type == o.type && sub_id == o.sub_id && obj_id == o.obj_id && access == o.access &&
           data == o.data;
  }
};

inline std::vector<std::uint8_t> EncodeFrame(const Frame& f) {
  std::vector<std::uint8_t> body{
      static_cast<std::uint8_t>(f.data.size() + 2), static_cast<std::uint8_t>(f.type),
      static_cast<std::uint8_t>(f.sub_id), static_cast<std::uint8_t>(f.obj_id * 4 + f.access)};
  body.insert(body.end(), f.data.begin(), f.data.end());
  const std::uint16_t crc = BitwiseCrc(body.data(), body.size());
  std::vector<std::uint8_t> out;
  out.push_back(0x55);
  for (const std::uint8_t b : body) out.push_back(b);
  out.push_back(static_cast<std::uint8_t>(crc % 256));
  out.push_back(static_cast<std::uint8_t>(crc / 256));
  return out;
}

inline std::vector<std::uint8_t> FloatBytes(float value) {
  unsigned char raw[4];
  std::memcpy(raw, &value, 4);
  // x86 and every machine tippick builds on are little-endian, as IQUART is.
  return std::vector<std::uint8_t>(raw, raw + 4);
}

inline std::optional<float> FloatOf(const Frame& f) {
  if (f.data.size() != 4) return std::nullopt;
  float value;
  std::memcpy(&value, f.data.data(), 4);
  return value;
}

// The frames of a stream that holds only whole, valid frames (what a host writes);
// nullopt at the first byte that breaks that.
inline std::optional<std::vector<Frame>> ParseCleanStream(const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> frames;
  std::size_t at = 0;
  while (at < bytes.size()) {
    if (bytes[at] != 0x55 || at + 1 >= bytes.size()) return std::nullopt;
    const std::size_t len = bytes[at + 1];
    if (len < 2 || at + len + 5 > bytes.size()) return std::nullopt;
    const std::uint16_t crc = BitwiseCrc(&bytes[at + 1], len + 2);
    if (bytes[at + len + 3] != crc % 256 || bytes[at + len + 4] != crc / 256) return std::nullopt;
    Frame f;
    f.type = bytes[at + 2];
    f.sub_id = bytes[at + 3];
    f.obj_id = bytes[at + 4] / 4;
    f.access = bytes[at + 4] % 4;
    f.data.assign(bytes.begin() + static_cast<long>(at + 5),
                  bytes.begin() + static_cast<long>(at + 3 + len));
    frames.push_back(f);
    at += len + 5;
  }
  return frames;
}

}  // namespace tippick::independent
