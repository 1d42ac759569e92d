// Fuzz target: any text given to the configuration parser, read as TOML and as JSON, must parse or
// be refused with a ConfigError; never a crash or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "neuroshard/ensemble/protocol_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  namespace ens = neuroshard::ensemble;
  for (const char* format : {"toml", "json"}) {
    try {
      ens::parse_protocol_config(text, format, "fuzz", "/data");
    } catch (const ens::ConfigError&) {
    }
  }
  return 0;
}
