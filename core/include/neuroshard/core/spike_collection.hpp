#pragma once
// Threshold tests as a vectorisable pass: each block of 32 neurons is tested into the bits of one
// word (no branch per neuron; the compiler turns the shifts and ors into vector compares and a
// reduction), then the few set bits are found with countr_zero.
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/core/spike_history.hpp"

namespace neuroshard {

// Appends to `spikes`, in increasing order, every i in [0, n) with fires(i) true.
template <class Fires>
inline void collect_spikes(std::size_t n, Fires&& fires, std::vector<Index>& spikes) {
  constexpr std::size_t kBlock = 32;
  std::size_t base = 0;
  for (; base + kBlock <= n; base += kBlock) {
    std::uint32_t bits = 0;
    for (std::size_t j = 0; j < kBlock; ++j) bits |= static_cast<std::uint32_t>(fires(base + j) ? 1u : 0u) << j;
    while (bits != 0) {
      spikes.push_back(static_cast<Index>(base + static_cast<std::size_t>(std::countr_zero(bits))));
      bits &= bits - 1;
    }
  }
  for (; base < n; ++base)
    if (fires(base)) spikes.push_back(static_cast<Index>(base));
}

// For models that test their thresholds in the pass that integrates them (one walk over the state
// instead of two) and keep each answer as 0 or 1: appends the neurons whose answer was 1.
inline void collect_fired(std::span<const std::int32_t> fired, std::vector<Index>& spikes) {
  collect_spikes(fired.size(), [&](std::size_t i) { return fired[i] != 0; }, spikes);
}

}  // namespace neuroshard
