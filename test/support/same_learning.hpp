#pragma once
// For tests that run one small expert through two delivery paths and require the same bits: the
// expert with spike rasters of its inputs and excitatory neurons, and the comparison of two runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "float_bits.hpp"
#include "small_expert.hpp"

namespace neuroshard::test_support {

struct WatchedSmallExpert : SmallExpert {
  SpikeRasterMonitor& exc_spikes = partition.monitor_spikes(exc);
  SpikeRasterMonitor& input_spikes = partition.monitor_spikes(input);
  using SmallExpert::SmallExpert;
};

// Every input and excitatory spike, weight, pre-synaptic trace, membrane, conductance and
// threshold of two runs, and their event counts, are equal; the runs had at least
// `min_exc_spikes` excitatory spikes (so that STDP acted) and changed some weight by more than
// 1e-3 from `untrained`.
inline void expect_same_learning(const WatchedSmallExpert& a, const WatchedSmallExpert& b, std::size_t min_exc_spikes,
                                 const SynapseMatrix& untrained) {
  ASSERT_EQ(a.input_spikes.events(), b.input_spikes.events());
  ASSERT_GT(a.exc_spikes.events().size(), min_exc_spikes) << "the test needs post-synaptic spikes for STDP";
  EXPECT_EQ(a.exc_spikes.events(), b.exc_spikes.events());
  EXPECT_EQ(float_bits(a.plastic.matrix().weights()), float_bits(b.plastic.matrix().weights()));
  EXPECT_EQ(a.plastic.events(), b.plastic.events());
  EXPECT_GT(a.plastic.events(), 0u);
  const Step now = a.partition.now();
  for (std::uint32_t k = 0; k < a.plastic.matrix().size(); ++k)
    ASSERT_EQ(a.plastic.rule().pre_trace(a.plastic.matrix(), k, now), b.plastic.rule().pre_trace(b.plastic.matrix(), k, now))
        << "synapse " << k;
  for (Index j = 0; j < SmallExpert::kNeurons; ++j) {
    EXPECT_EQ(a.exc.state().v[j], b.exc.state().v[j]) << "neuron " << j;
    EXPECT_EQ(a.exc.state().ge[j], b.exc.state().ge[j]) << "neuron " << j;
    EXPECT_EQ(a.exc.state().theta_scaled[j], b.exc.state().theta_scaled[j]) << "neuron " << j;
  }
  float largest_change = 0.f;  // the comparison is not of two untouched matrices
  for (std::uint32_t k = 0; k < untrained.size(); ++k)
    largest_change = std::max(largest_change, std::abs(a.plastic.matrix().weights()[k] - untrained.weights()[k]));
  EXPECT_GT(largest_change, 1e-3f);
}

}  // namespace neuroshard::test_support
