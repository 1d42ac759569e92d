// PartitionConfig::flush_subnormals: a small expert (Poisson inputs -> adaptive LIF <-> LIF, trace
// STDP) run with subnormals flushed and with IEEE arithmetic must give the same spikes, weights and
// membrane potentials bit for bit; the conductances may differ only where the IEEE run holds a
// subnormal and the flushed one a zero. The thread's floating-point mode is restored afterwards.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

#include "../support/float_bits.hpp"
#include "../support/small_expert.hpp"
#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::float_bits;
using neuroshard::test_support::kDt;

struct FlushedOrNot : test_support::SmallExpert {
  SpikeRasterMonitor& exc_spikes = partition.monitor_spikes(exc);
  SpikeRasterMonitor& inh_spikes = partition.monitor_spikes(inh);

  explicit FlushedOrNot(bool flush)
      : SmallExpert({.dt_ms = kDt, .seed = 3, .max_delay_ms = 4.0, .flush_subnormals = flush},
                    test_support::small_expert_input(4, 8, false)) {}

  // Two presentations with long silences after them, where every conductance decays through the
  // subnormal range to zero; learning on.
  void run() {
    partition.set_learning(true);
    for (int presentation = 0; presentation < 2; ++presentation) {
      normalise_incoming(plastic.matrix(), 40.0);
      input.state().set_all(70.f);
      partition.run(200);
      input.state().set_all(0.f);
      partition.run(150);
      for (int s = 0; s < 40; ++s) partition.step();  // step() sets the mode as run() does
    }
    // And stop 88 ms into a silence: the input conductances are then in their subnormal tails.
    input.state().set_all(70.f);
    partition.run(200);
    input.state().set_all(0.f);
    partition.run(88);
  }
};

// Both conductances equal, or the IEEE one subnormal where the flushed one is zero.
void expect_equal_but_subnormal_tails(std::span<const float> ieee, std::span<const float> flushed, const char* what,
                                      std::size_t& tails) {
  for (std::size_t i = 0; i < ieee.size(); ++i) {
    if (std::bit_cast<std::uint32_t>(ieee[i]) == std::bit_cast<std::uint32_t>(flushed[i])) continue;
    EXPECT_EQ(flushed[i], 0.f) << what << " " << i;
    EXPECT_EQ(std::fpclassify(ieee[i]), FP_SUBNORMAL) << what << " " << i << ": " << ieee[i];
    ++tails;
  }
}

TEST(FlushSubnormals, SameSpikesWeightsAndPotentialsOnlyTheSubnormalTailsDiffer) {
  FlushedOrNot ieee(false), flushed(true);
  ieee.run();
  flushed.run();
  ASSERT_GT(ieee.exc_spikes.events().size(), 20u) << "the test needs spikes";
  EXPECT_EQ(flushed.exc_spikes.events(), ieee.exc_spikes.events());
  EXPECT_EQ(flushed.inh_spikes.events(), ieee.inh_spikes.events());
  EXPECT_EQ(float_bits(flushed.plastic.matrix().weights()), float_bits(ieee.plastic.matrix().weights()));
  EXPECT_EQ(float_bits(flushed.exc.state().v), float_bits(ieee.exc.state().v));
  EXPECT_EQ(float_bits(flushed.inh.state().v), float_bits(ieee.inh.state().v));
  EXPECT_EQ(float_bits(flushed.exc.state().theta_scaled), float_bits(ieee.exc.state().theta_scaled));
  EXPECT_EQ(flushed.exc.state().theta_gain, ieee.exc.state().theta_gain);
  std::size_t tails = 0;
  expect_equal_but_subnormal_tails(ieee.exc.state().ge, flushed.exc.state().ge, "exc ge", tails);
  expect_equal_but_subnormal_tails(ieee.exc.state().gi, flushed.exc.state().gi, "exc gi", tails);
  expect_equal_but_subnormal_tails(ieee.inh.state().ge, flushed.inh.state().ge, "inh ge", tails);
  EXPECT_GT(tails, 0u) << "the comparison must meet subnormal conductances";
}

TEST(FlushSubnormals, TheThreadsModeIsRestoredAfterARun) {
  FlushedOrNot flushed(true);
  flushed.partition.run(5);
  volatile float small = FLT_MIN;
  const float half = small / 2.f;  // subnormal under IEEE arithmetic, zero if flushing had leaked
  EXPECT_EQ(std::fpclassify(half), FP_SUBNORMAL);
}

}  // namespace
