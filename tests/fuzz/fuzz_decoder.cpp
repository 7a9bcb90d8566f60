// libFuzzer target: the stream decoder must take any bytes, in any chunking, and
// either give frames or a ProtocolError — never crash, hang or read out of bounds.
// Every frame it gives must encode back to the very bytes it came from.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "acquisition/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotary::acquisition;
  if (size == 0) return 0;
  // The first byte picks the chunk size, so that split frames are exercised too.
  const std::size_t chunk = 1 + data[0] % 61;
  std::span<const std::uint8_t> bytes(data + 1, size - 1);
  Decoder decoder;
  std::size_t consumed = 0;
  try {
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      decoder.feed(bytes.subspan(i, std::min(chunk, bytes.size() - i)));
      while (auto frame = decoder.next()) {
        const auto again = encode(*frame);
        if (again.size() > bytes.size() - consumed ||
            !std::equal(again.begin(), again.end(), bytes.begin() + static_cast<std::ptrdiff_t>(consumed))) {
          std::abort();  // a frame that does not re-encode to its own bytes
        }
        consumed += again.size();
      }
    }
  } catch (const ProtocolError&) {
  }
  return 0;
}
