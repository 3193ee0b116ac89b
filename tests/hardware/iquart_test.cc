#include "tippick/hardware/iquart.h"

#include <catch2/catch.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hardware/independent_iquart.h"

namespace tippick {
namespace {

namespace iq = iquart;
using Bytes = std::vector<std::uint8_t>;

independent::Frame AsFrame(const iq::Message& m) {
  return independent::Frame{m.type, m.sub_id, m.obj_id, static_cast<int>(m.access), m.data};
}

std::vector<iq::Message> DecodeAll(iq::Decoder& decoder) {
  std::vector<iq::Message> out;
  while (std::optional<iq::Message> m = decoder.Next()) out.push_back(*m);
  return out;
}

iq::Message RandomMessage(std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255), obj(0, iq::kMaxObjId), access(0, 3);
  std::uniform_int_distribution<std::size_t> size(0, iq::kMaxDataBytes);
  iq::Message m{static_cast<std::uint8_t>(byte(rng)),
                static_cast<std::uint8_t>(byte(rng)),
                static_cast<std::uint8_t>(obj(rng)),
                static_cast<iq::Access>(access(rng)),
                {}};
  m.data.resize(size(rng));
  for (std::uint8_t& b : m.data) b = static_cast<std::uint8_t>(byte(rng));
  return m;
}

// What a decoder accounts for: every byte fed is in a good frame, discarded, or buffered.
void CheckBytesAccounted(const iq::Decoder& d, std::size_t fed, std::size_t good_frame_bytes) {
  CHECK(fed == good_frame_bytes + d.discarded_bytes() + d.buffered());
}

TEST_CASE("iquart: set ctrl_angle = 1.0 on module 0 is the protocol's worked example",
          "[hardware]") {
  const Bytes expected{0x55, 0x06, 0x3b, 0x03, 0x01, 0x00, 0x00, 0x80, 0x3f, 0xc2, 0x1b};
  CHECK(iq::Encode(iq::FloatSet(iq::type::kMultiTurnAngleControl, iq::angle::kCtrlAngle, 0,
                                1.0f)) == expected);
  iq::Decoder decoder;
  decoder.Feed(expected);
  const std::optional<iq::Message> m = decoder.Next();
  REQUIRE(m);
  CHECK(m->type == 59);
  CHECK(m->sub_id == 3);
  CHECK(m->obj_id == 0);
  CHECK(m->access == iq::Access::kSet);
  CHECK(iq::ReadFloat(*m) == 1.0f);
}

TEST_CASE("iquart: the CRC is CCITT-FALSE (check value 0x29B1) and equals a bitwise CRC",
          "[hardware]") {
  const std::string check = "123456789";
  const Bytes ascii(check.begin(), check.end());
  CHECK(iq::Crc16(ascii.data(), ascii.size()) == 0x29B1);
  CHECK(independent::BitwiseCrc(ascii.data(), ascii.size()) == 0x29B1);
  CHECK(iq::Crc16(nullptr, 0) == 0xFFFF);
  std::mt19937 rng(29);
  std::uniform_int_distribution<int> byte(0, 255), size(1, 200);
  for (int i = 0; i < 500; ++i) {
    Bytes bytes(static_cast<std::size_t>(size(rng)));
    for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(byte(rng));
    REQUIRE(iq::Crc16(bytes.data(), bytes.size()) ==
            independent::BitwiseCrc(bytes.data(), bytes.size()));
  }
}

TEST_CASE("iquart: the encoder agrees with an independent one and the decoder inverts it",
          "[hardware]") {
  std::mt19937 rng(59);
  for (int i = 0; i < 500; ++i) {
    const iq::Message m = RandomMessage(rng);
    const Bytes frame = iq::Encode(m);
    REQUIRE(frame == independent::EncodeFrame(AsFrame(m)));
    REQUIRE(frame.size() <= iq::kMaxPacketBytes);
    iq::Decoder decoder;
    decoder.Feed(frame);
    const std::optional<iq::Message> back = decoder.Next();
    REQUIRE(back);
    REQUIRE(*back == m);
    REQUIRE(!decoder.Next());
  }
}

TEST_CASE("iquart: every message kind round-trips with its value", "[hardware]") {
  const std::vector<iq::Message> kinds{
      iq::FloatSet(iq::type::kMultiTurnAngleControl, iq::angle::kAngleKp, 63, 2.5f),
      iq::FloatReply(iq::type::kBrushlessDrive, iq::drive::kEstMotorTorque, 1, -0.125f),
      iq::Get(iq::type::kMultiTurnAngleControl, iq::angle::kObsAngularDisplacement, 7),
      iq::Command(iq::type::kMultiTurnAngleControl, iq::angle::kCtrlCoast, 0),
      iq::Message{iq::type::kSerialInterface,
                  iq::serial::kBaudRate,
                  2,
                  iq::Access::kSave,
                  {0x00, 0xC2, 0x01, 0x00}},
      iq::Message{1, 2, 3, iq::Access::kSet, Bytes(iq::kMaxDataBytes, 0x55)},
  };
  iq::Decoder decoder;
  for (const iq::Message& m : kinds) decoder.Feed(iq::Encode(m));
  CHECK(DecodeAll(decoder) == kinds);
  CHECK(decoder.good_frames() == kinds.size());
  CHECK(decoder.bad_frames() == 0);
  CHECK(decoder.discarded_bytes() == 0);
  CHECK(iq::ReadFloat(kinds[0]) == 2.5f);
  CHECK(iq::ReadFloat(kinds[1]) == -0.125f);
  CHECK(!iq::ReadFloat(kinds[2]));  // no data
  CHECK(!iq::ReadFloat(kinds[5]));  // 57 bytes
  CHECK(kinds[2].access == iq::Access::kGet);
  CHECK(kinds[3].access == iq::Access::kSet);
  CHECK(kinds[3].data.empty());
  // The float's bytes are little-endian IEEE single: 2.5f is 0x40200000.
  CHECK(kinds[0].data == Bytes{0x00, 0x00, 0x20, 0x40});
}

TEST_CASE("iquart: Encode refuses a module id over 63 and a payload over 59 bytes", "[hardware]") {
  CHECK_THROWS_AS(iq::Encode(iq::Get(59, 11, 64)), std::invalid_argument);
  CHECK_THROWS_AS(iq::Encode(iq::Message{59, 3, 0, iq::Access::kSet, Bytes(iq::kMaxDataBytes + 1)}),
                  std::invalid_argument);
  CHECK(iq::Encode(iq::Message{59, 3, 0, iq::Access::kSet, Bytes(iq::kMaxDataBytes)}).size() == 64);
}

TEST_CASE("iquart: the decoder resynchronises after leading garbage", "[hardware]") {
  const iq::Message m = iq::FloatReply(59, 11, 1, 0.75f);
  // Garbage with false starts: a 0x55 with an impossible length, one with a length
  // that swallows part of the frame.
  const Bytes garbage{0x00, 0x12, 0x55, 0xF0, 0x33, 0x55, 0x04, 0x01, 0x02};
  Bytes stream = garbage;
  const Bytes frame = iq::Encode(m);
  stream.insert(stream.end(), frame.begin(), frame.end());
  iq::Decoder decoder;
  decoder.Feed(stream);
  CHECK(DecodeAll(decoder) == std::vector<iq::Message>{m});
  CHECK(decoder.bad_frames() == 2);
  CHECK(decoder.discarded_bytes() == garbage.size());
  CheckBytesAccounted(decoder, stream.size(), frame.size());
}

TEST_CASE("iquart: a frame with a flipped byte is dropped and the next ones decoded",
          "[hardware]") {
  const iq::Message a = iq::FloatReply(59, 12, 0, -3.5f);
  std::vector<iq::Message> after;
  for (int i = 0; i < 6; ++i)
    after.push_back(iq::FloatReply(50, 37, 1, 0.25f * static_cast<float>(i)));
  for (std::size_t flip = 1; flip < iq::Encode(a).size(); ++flip) {
    Bytes stream = iq::Encode(a);
    stream[flip] ^= 0x10;  // a length byte of 0x16 waits for 27 bytes: the frames after supply them
    std::size_t good_bytes = 0;
    for (const iq::Message& m : after) {
      const Bytes good = iq::Encode(m);
      stream.insert(stream.end(), good.begin(), good.end());
      good_bytes += good.size();
    }
    iq::Decoder decoder;
    decoder.Feed(stream);
    INFO("flipped byte " << flip);
    CHECK(DecodeAll(decoder) == after);
    CHECK(decoder.bad_frames() >= 1);
    CheckBytesAccounted(decoder, stream.size(), good_bytes);
  }
}

TEST_CASE("iquart: a torn frame followed by a good one loses only the torn frame", "[hardware]") {
  const Bytes torn_source = iq::Encode(iq::FloatSet(59, 3, 5, 1.25f));
  const iq::Message b = iq::FloatReply(59, 11, 5, 1.2f);
  for (std::size_t cut = 1; cut < torn_source.size(); ++cut) {
    Bytes stream(torn_source.begin(), torn_source.begin() + static_cast<long>(cut));
    const Bytes good = iq::Encode(b);
    stream.insert(stream.end(), good.begin(), good.end());
    iq::Decoder decoder;
    decoder.Feed(stream);
    INFO("torn after " << cut << " bytes");
    CHECK(DecodeAll(decoder) == std::vector<iq::Message>{b});
    CheckBytesAccounted(decoder, stream.size(), good.size());
  }
}

TEST_CASE("iquart: a frame fed one byte at a time decodes at its last byte", "[hardware]") {
  const iq::Message m = iq::FloatReply(50, 37, 3, 0.4f);
  const Bytes frame = iq::Encode(m);
  iq::Decoder decoder;
  for (std::size_t i = 0; i + 1 < frame.size(); ++i) {
    decoder.Feed(&frame[i], 1);
    REQUIRE(!decoder.Next());
    REQUIRE(decoder.buffered() == i + 1);
  }
  decoder.Feed(&frame.back(), 1);
  CHECK(decoder.Next() == m);
  CHECK(decoder.buffered() == 0);
}

TEST_CASE("iquart: in a seeded stream of frames and noise every intact frame is decoded",
          "[hardware]") {
  std::mt19937 rng(2018);
  std::uniform_int_distribution<int> byte(0, 255), noise_length(1, 24);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  Bytes stream;
  std::vector<iq::Message> intact;
  std::size_t intact_bytes = 0;
  // Noise between frames is rich in false starts (0x55). Noise inside a frame has none:
  // noise ending in 0x55 inserted after a frame's start byte would make it whole again.
  // (0x55 ^ 0x01 below is 0x54, still no start.)
  const auto noise = [&](double start_share) {
    Bytes n(static_cast<std::size_t>(noise_length(rng)));
    for (std::uint8_t& b : n) {
      b = static_cast<std::uint8_t>(chance(rng) < start_share ? 0x55 : byte(rng));
      if (start_share == 0.0 && b == 0x55) b = 0x56;
    }
    return n;
  };
  for (int i = 0; i < 3000; ++i) {
    if (chance(rng) < 0.3) {
      const Bytes n = noise(0.1);
      stream.insert(stream.end(), n.begin(), n.end());
    }
    const iq::Message m = RandomMessage(rng);
    Bytes frame = iq::Encode(m);
    if (chance(rng) < 0.2) {  // noise inside the frame: it is lost
      // Before the CRC's two bytes, and differing from the byte it displaces: noise
      // just before the last byte that began with that byte would leave a whole frame.
      Bytes n = noise(0.0);
      const long at =
          std::uniform_int_distribution<long>(1, static_cast<long>(frame.size()) - 2)(rng);
      if (n[0] == frame[static_cast<std::size_t>(at)]) n[0] ^= 0x01;
      frame.insert(frame.begin() + at, n.begin(), n.end());
    } else {
      intact.push_back(m);
      intact_bytes += frame.size();
    }
    stream.insert(stream.end(), frame.begin(), frame.end());
  }
  // A false start near the end waits for up to 64 bytes: zeros (never a start) supply them.
  stream.insert(stream.end(), iq::kMaxPacketBytes, 0x00);
  iq::Decoder decoder;
  std::vector<iq::Message> decoded;
  for (std::size_t at = 0; at < stream.size();) {  // in reads of 1 to 100 bytes
    const std::size_t n =
        std::min(stream.size() - at, static_cast<std::size_t>(1 + byte(rng) % 100));
    decoder.Feed(&stream[at], n);
    at += n;
    for (std::optional<iq::Message> m; (m = decoder.Next());) decoded.push_back(*m);
    REQUIRE(decoder.buffered() < iq::kMaxPacketBytes);
  }
  CHECK(decoded.size() == intact.size());
  CHECK(decoded == intact);
  CHECK(decoder.good_frames() == intact.size());
  CHECK(decoder.bad_frames() > 0);
  CheckBytesAccounted(decoder, stream.size(), intact_bytes);
}

TEST_CASE("iquart: the decoder's memory stays bounded on garbage and unread frames", "[hardware]") {
  iq::Decoder decoder;
  std::mt19937 rng(64);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes garbage(1 << 20);
  for (std::uint8_t& b : garbage) b = static_cast<std::uint8_t>(byte(rng));
  decoder.Feed(garbage);
  CHECK(decoder.buffered() < iq::kMaxPacketBytes);
  CHECK(decoder.good_frames() == 0);  // no false start in this seed's megabyte passes its CRC
  CHECK(decoder.bad_frames() > 0);
  CheckBytesAccounted(decoder, garbage.size(), 0);
  // Frames never taken out: the oldest go first, the newest kMaxQueued stay.
  iq::Decoder unread;
  const std::size_t total = iq::Decoder::kMaxQueued + 100;
  for (std::size_t i = 0; i < total; ++i)
    unread.Feed(iq::Encode(iq::FloatReply(59, 11, 0, static_cast<float>(i))));
  CHECK(unread.dropped_messages() == 100);
  const std::vector<iq::Message> kept = DecodeAll(unread);
  REQUIRE(kept.size() == iq::Decoder::kMaxQueued);
  CHECK(iq::ReadFloat(kept.front()) == 100.0f);
  CHECK(iq::ReadFloat(kept.back()) == static_cast<float>(total - 1));
}

}  // namespace
}  // namespace tippick
