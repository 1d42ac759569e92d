#pragma once
// The CRC-32 that model files and result files carry to show they are whole.
#include <boost/crc.hpp>

#include <cstdint>
#include <string_view>

namespace neuroshard::ensemble {

inline std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace neuroshard::ensemble
