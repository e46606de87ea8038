// libFuzzer target: the drivers' JSON parameter files: the parser with its
// duplicate-key check (bdem::config::parse_json_text) and the compression
// drivers' reader (bdem::read_compression_config, through a file in a private
// temporary folder). Any input either reads or is refused with bdem::Error;
// anything else (a JSON library exception escaping, a sanitizer report) is
// a crash. See scripts/fuzz.sh.
#include <bdem/concrete/config_json.hpp>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::string private_folder() {
  char name[] = "/tmp/bdem_fuzz_json_XXXXXX";
  if (!mkdtemp(name)) std::abort();
  return name;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string folder = private_folder();
  const std::string text(reinterpret_cast<const char*>(data), size);
  bdem::config::Json json;
  try {
    json = bdem::config::parse_json_text(text, "fuzz.json");
  } catch (const bdem::Error&) {
    return 0;
  }
  // A protocol file named by an absolute path could be any file of this
  // machine (/dev/zero never ends): the reader is fuzzed on its own.
  if (json.is_object() && json.contains("protocol") && json["protocol"].is_object() &&
      json["protocol"].contains("file") && json["protocol"]["file"].is_string() &&
      !std::filesystem::path(json["protocol"]["file"].get<std::string>()).is_relative())
    return 0;
  const std::string path = folder + "/p.json";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), std::streamsize(text.size()));
    if (!out) std::abort();
  }
  try {
    bdem::CompressionRunConfig c;
    bdem::read_compression_config(path, c);
  } catch (const bdem::Error&) {
  }
  return 0;
}
