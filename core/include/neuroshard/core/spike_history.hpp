#pragma once
// The spike queue of a population: a ring holding, for each of the last `depth` steps, the ids of
// the neurons that fired (Auryn's SpikeDelay). A projection with delay d reads slot t - d, so
// one queue serves every outgoing projection and every per-synapse delay.
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/core/time.hpp"

namespace neuroshard {

using Index = std::uint32_t;

class SpikeHistory {
 public:
  // Holds at least `depth` steps; the ring is a power of two long, so a step finds its slot with a
  // mask instead of a 64-bit division (several a step, one per population and projection).
  void set_depth(std::size_t depth) {
    const std::size_t slots = std::bit_ceil(depth);
    if (slots > slots_.size()) slots_.resize(slots);
  }
  std::size_t depth() const { return slots_.size(); }

  // Stores the spikes of step t (every step must be stored, empty or not, to overwrite old slots).
  void store(Step t, std::span<const Index> spikes) {
    auto& slot = slots_[slot_of(t)];
    slot.assign(spikes.begin(), spikes.end());  // capacity is kept: no allocation once warmed up
  }
  // The spikes emitted at step t; valid for the last depth() stored steps.
  std::span<const Index> at(Step t) const { return slots_[slot_of(t)]; }

  // Walks forward from step t one step at a time, without a division per step.
  class Cursor {
   public:
    Cursor(const SpikeHistory& history, Step t) : history_(history), slot_(history.slot_of(t)) {}
    std::span<const Index> spikes() const { return history_.slots_[slot_]; }
    void forward() { slot_ = slot_ + 1 == history_.slots_.size() ? 0 : slot_ + 1; }

   private:
    const SpikeHistory& history_;
    std::size_t slot_;
  };

  void clear() {
    for (auto& slot : slots_) slot.clear();
  }

 private:
  std::size_t slot_of(Step t) const { return static_cast<std::size_t>(t) & (slots_.size() - 1); }
  std::vector<std::vector<Index>> slots_{1};
};

}  // namespace neuroshard
