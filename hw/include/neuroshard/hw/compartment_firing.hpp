#pragma once
// The firing rule of the hardware layer's compartments, float and fixed-point alike: a neuron fires
// when v is above its threshold, it is not refractory and more than the hold-off has passed since
// its last spike; a spike sets v to the reset value and starts both counts. One definition, so
// that a float model and its integer twin cannot drift apart here.
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/core/spike_collection.hpp"

namespace neuroshard::hw {

// State: the model's structure of arrays, with v, threshold, refractory_left and since_spike.
template <class State>
void collect_compartment_spikes(const State& s, std::int32_t holdoff_steps, std::vector<Index>& spikes) {
  const auto* __restrict v = s.v.data();
  const auto* __restrict threshold = s.threshold.data();
  const std::int32_t* __restrict left = s.refractory_left.data();
  const std::int32_t* __restrict since = s.since_spike.data();
  collect_spikes(
      s.v.size(), [&](std::size_t i) { return (v[i] > threshold[i]) & (left[i] == 0) & (since[i] > holdoff_steps); },
      spikes);
}

template <class State, class Value>
void reset_compartments(State& s, Value v_reset, std::int32_t refractory_steps, std::span<const Index> spiked) {
  for (Index i : spiked) {
    s.v[i] = v_reset;
    s.refractory_left[i] = refractory_steps;
    s.since_spike[i] = 0;
  }
}

}  // namespace neuroshard::hw
