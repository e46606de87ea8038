// libFuzzer target: the packing text reader (io/packing_text.hpp).
// Any input either reads or is refused with bdem::Error; what reads, the
// writer writes and the reader reads back to an equal packing (double and
// float readers). Anything else (another exception, a sanitizer report, a
// round-trip mismatch) is a crash. See scripts/fuzz.sh.
#include <bdem/io/packing_text.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

template <class S>
void check(const std::string& text) {
  bdem::Packing<S> p;
  try {
    std::istringstream in(text);
    p = bdem::read_packing_text<S>(in, "fuzz");
  } catch (const bdem::Error&) {
    return;  // refused, with a message: fine
  }
  std::ostringstream out;
  bdem::write_packing_text(out, p);  // must not refuse what the reader accepted
  std::istringstream again(out.str());
  const auto q = bdem::read_packing_text<S>(again, "fuzz round trip");
  if (!(q == p)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check<double>(text);
  check<float>(text);
  return 0;
}
