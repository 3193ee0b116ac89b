// libFuzzer harness for the IQUART decoder: any byte stream, fed in pieces whose sizes
// come from the input itself, must decode without a crash, keep its memory bounded
// and account for every byte: fed = bytes of good frames + discarded + buffered.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "tippick/hardware/iquart.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace iq = tippick::iquart;
  iq::Decoder decoder;
  std::uint64_t fed = 0, good_bytes = 0;
  std::size_t at = 0;
  while (at < size) {
    const std::size_t piece = 1 + data[at] % 23;  // the first byte of each piece sets its size
    const std::size_t n = piece < size - at ? piece : size - at;
    decoder.Feed(data + at, n);
    fed += n;
    at += n;
    while (const auto message = decoder.Next()) {
      // A decoded message re-encodes to a frame of its own size.
      good_bytes += iq::Encode(*message).size();
    }
    if (decoder.buffered() >= iq::kMaxPacketBytes) std::abort();
  }
  if (decoder.dropped_messages() != 0) std::abort();  // Next() was called after every feed
  if (fed != good_bytes + decoder.discarded_bytes() + decoder.buffered()) std::abort();
  return 0;
}
