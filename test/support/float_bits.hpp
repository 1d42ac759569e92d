#pragma once
// The bit patterns of floats, so that tests compare values bit for bit (and show which differ).
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace neuroshard::test_support {

inline std::vector<std::uint32_t> float_bits(std::span<const float> values) {
  std::vector<std::uint32_t> out(values.size());
  std::memcpy(out.data(), values.data(), values.size() * sizeof(float));
  return out;
}

}  // namespace neuroshard::test_support
