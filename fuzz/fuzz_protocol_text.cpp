// libFuzzer target: the loading protocol reader (bdem::Protocol::parse).
// Any input either reads or is refused with bdem::Error; what reads, to_text
// writes and parse reads back to the same segments. Anything else is a
// crash. See scripts/fuzz.sh.
#include <bdem/rig/protocol.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bdem::Protocol p;
  try {
    std::istringstream in(text);
    p = bdem::Protocol::parse(in, "fuzz");
  } catch (const bdem::Error&) {
    return 0;
  }
  std::istringstream again(p.to_text());
  const auto q = bdem::Protocol::parse(again, "fuzz round trip");
  if (!(q.segments == p.segments)) std::abort();
  return 0;
}
