#pragma once
// The CRC-32 of IEEE 802.3 (reflected polynomial 0xEDB88320), bit by bit: an independent check of
// the checksum neuroshard's model files carry, and a way for tests to forge a well-formed file
// that differs in one field only.
#include <cstdint>
#include <string_view>

namespace neuroshard::testing {

inline std::uint32_t reference_crc32(std::string_view bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

}  // namespace neuroshard::testing
