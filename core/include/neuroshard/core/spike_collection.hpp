#pragma once
// Threshold tests as a vectorisable pass: neurons are tested in chunks into a byte mask (no
// branch per neuron), then the few set bytes are found eight at a time.
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "neuroshard/core/spike_history.hpp"

namespace neuroshard {

// Appends to `spikes`, in increasing order, every i in [0, n) with fires(i) true.
template <class Fires>
inline void collect_spikes(std::size_t n, Fires&& fires, std::vector<Index>& spikes) {
  constexpr std::size_t kChunk = 512;
  alignas(64) std::uint8_t mask[kChunk];
  for (std::size_t base = 0; base < n; base += kChunk) {
    const std::size_t len = std::min(kChunk, n - base);
    for (std::size_t i = 0; i < len; ++i) mask[i] = fires(base + i) ? 1 : 0;
    std::size_t i = 0;
    for (; i + 8 <= len; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, mask + i, 8);
      while (word != 0) {
        spikes.push_back(static_cast<Index>(base + i + std::countr_zero(word) / 8));
        word &= word - 1;
      }
    }
    for (; i < len; ++i)
      if (mask[i]) spikes.push_back(static_cast<Index>(base + i));
  }
}

}  // namespace neuroshard
