#pragma once
/// IQUART, the serial protocol of the IQinetics (Vertiq) motor controllers
/// (docs/hardware.md, "IQUART driver"). A frame is
///   0x55 | len | type | payload[len] | crc_lo | crc_hi
/// with len <= 59, the CRC-16/CCITT-FALSE of len, type and payload, sent low byte
/// first. A standard message's payload is sub_id | (obj_id << 2 | access) | data, its
/// multi-byte values little-endian, its floats IEEE-754 single precision.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace tippick::iquart {

inline constexpr std::uint8_t kStartByte = 0x55;
/// Start byte, len, type and the two CRC bytes around the payload.
inline constexpr std::size_t kFrameOverhead = 5;
inline constexpr std::size_t kMaxPacketBytes = 64;
inline constexpr std::size_t kMaxPayloadBytes = kMaxPacketBytes - kFrameOverhead;  // 59
/// sub_id and the obj_id/access byte precede a standard message's data.
inline constexpr std::size_t kMaxDataBytes = kMaxPayloadBytes - 2;  // 57
/// Module ids are 6 bits.
inline constexpr int kMaxObjId = 63;

/// What a standard message asks or tells.
enum class Access : std::uint8_t { kGet = 0, kSet = 1, kSave = 2, kReply = 3 };

/// Message types (the client's "type id").
namespace type {
inline constexpr std::uint8_t kSerialInterface = 16;
inline constexpr std::uint8_t kBrushlessDrive = 50;
inline constexpr std::uint8_t kMultiTurnAngleControl = 59;
}  // namespace type

/// Sub-ids of type 59, multi-turn angle control. Floats in SI units.
namespace angle {
inline constexpr std::uint8_t kCtrlMode = 0;      ///< u8
inline constexpr std::uint8_t kCtrlBrake = 1;     ///< no data
inline constexpr std::uint8_t kCtrlCoast = 2;     ///< no data
inline constexpr std::uint8_t kCtrlAngle = 3;     ///< rad
inline constexpr std::uint8_t kCtrlVelocity = 4;  ///< rad/s
inline constexpr std::uint8_t kAngleKp = 5;
inline constexpr std::uint8_t kAngleKi = 6;
inline constexpr std::uint8_t kAngleKd = 7;
inline constexpr std::uint8_t kTimeout = 8;  ///< s without a message before the motor coasts
inline constexpr std::uint8_t kCtrlPwm = 9;
inline constexpr std::uint8_t kCtrlVolts = 10;               ///< V
inline constexpr std::uint8_t kObsAngularDisplacement = 11;  ///< rad
inline constexpr std::uint8_t kObsAngularVelocity = 12;      ///< rad/s
}  // namespace angle

/// Sub-ids of type 50, brushless drive.
namespace drive {
inline constexpr std::uint8_t kDriveSpinVolts = 4;   ///< V
inline constexpr std::uint8_t kObsAngle = 12;        ///< rad
inline constexpr std::uint8_t kObsVelocity = 13;     ///< rad/s
inline constexpr std::uint8_t kEstMotorAmps = 36;    ///< A
inline constexpr std::uint8_t kEstMotorTorque = 37;  ///< N m
}  // namespace drive

/// Sub-ids of type 16, the serial interface.
namespace serial {
inline constexpr std::uint8_t kBaudRate = 0;  ///< u32, default 115200
}  // namespace serial

/// One standard message; obj_id is the module id (0 to 63).
struct Message {
  std::uint8_t type = 0;
  std::uint8_t sub_id = 0;
  std::uint8_t obj_id = 0;
  Access access = Access::kGet;
  std::vector<std::uint8_t> data;
};

bool operator==(const Message& a, const Message& b);
inline bool operator!=(const Message& a, const Message& b) { return !(a == b); }

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor).
std::uint16_t Crc16(const std::uint8_t* bytes, std::size_t size);

/// The whole frame of `message`. Throws std::invalid_argument for obj_id > 63 or a
/// payload longer than 59 bytes (data longer than 57).
std::vector<std::uint8_t> Encode(const Message& message);

/// A set of a float value (ctrl_angle, gains, timeout).
Message FloatSet(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id, float value);
/// A module's reply carrying a float value.
Message FloatReply(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id, float value);
/// A get: no data; the module answers with a reply.
Message Get(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id);
/// A command without data (ctrl_coast, ctrl_brake): a set with no data.
Message Command(std::uint8_t type, std::uint8_t sub_id, std::uint8_t obj_id);
/// The float a message carries: exactly 4 data bytes, little-endian IEEE single;
/// nullopt for any other length.
std::optional<float> ReadFloat(const Message& message);

/// Turns a byte stream into messages. Feed() what the line delivered, then call Next()
/// until it returns nullopt. The decoder hunts for 0x55, checks len <= 59 and the CRC;
/// on a bad frame it drops that start byte and resynchronises on the next 0x55; on a
/// partial frame it waits for more bytes. Memory is bounded: fewer than 64 bytes of a
/// partial frame and at most kMaxQueued decoded messages (the oldest are dropped).
class Decoder {
 public:
  /// Decoded messages kept for Next(); more are dropped, oldest first.
  static constexpr std::size_t kMaxQueued = 1024;

  void Feed(const std::uint8_t* bytes, std::size_t size);
  void Feed(const std::vector<std::uint8_t>& bytes) { Feed(bytes.data(), bytes.size()); }
  /// The oldest decoded message not yet returned.
  std::optional<Message> Next();

  /// Frames with a valid CRC that hold a standard message.
  std::uint64_t good_frames() const { return good_frames_; }
  /// Frames refused: a length over 59, a CRC mismatch, or a valid frame too short
  /// for a standard message.
  std::uint64_t bad_frames() const { return bad_frames_; }
  /// Bytes consumed that were not part of a good frame (noise hunted past, the start
  /// bytes of bad frames, short frames). Fed bytes = good frames' bytes + discarded +
  /// buffered().
  std::uint64_t discarded_bytes() const { return discarded_bytes_; }
  /// Decoded messages dropped because kMaxQueued were waiting.
  std::uint64_t dropped_messages() const { return dropped_messages_; }
  /// Bytes held of a frame not yet complete (< 64).
  std::size_t buffered() const { return buffer_.size(); }

 private:
  void Parse();

  std::vector<std::uint8_t> buffer_;  // starts with 0x55 when not empty
  std::deque<Message> queue_;
  std::uint64_t good_frames_ = 0;
  std::uint64_t bad_frames_ = 0;
  std::uint64_t discarded_bytes_ = 0;
  std::uint64_t dropped_messages_ = 0;
};

}  // namespace tippick::iquart
