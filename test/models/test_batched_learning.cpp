// Batched learning (MatrixProjection with a BatchingRule: each spike's synapses arriving within a
// batch of steps delivered in one pass, the arrivals after a target spike undone and redone at
// the spike, those after a run's end undone at settle) against the step-by-step learning path on
// the same network: the small expert's shape with one delay per synapse up to 10 ms (rows longer
// than a batch), inputs fast enough that targets spike inside most batches, learning switched
// while spikes are in flight, runs cut at odd steps, weight normalisation between presentations.
// The two paths must give the same bits: every spike, weight, trace, membrane and the event count.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../support/error_message.hpp"
#include "../support/float_bits.hpp"
#include "../support/same_learning.hpp"
#include "../support/small_expert.hpp"
#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::float_bits;
using neuroshard::test_support::message_of;
using ::testing::AllOf;
using ::testing::HasSubstr;
using neuroshard::test_support::kDt;

constexpr Index kInputs = test_support::SmallExpert::kInputs, kNeurons = test_support::SmallExpert::kNeurons;

// Weights U[0, 0.6), delays U[0, 10) ms, one per synapse.
Dense long_delay_input() {
  RandomStream rng(21, {4});
  Eigen::MatrixXf w(kInputs, kNeurons), d(kInputs, kNeurons);
  for (Eigen::Index k = 0; k < w.size(); ++k) w(k) = float(0.6 * rng.uniform());
  for (Eigen::Index k = 0; k < d.size(); ++k) d(k) = float(10.0 * rng.uniform());
  return {w, d};
}

struct Learner : test_support::WatchedSmallExpert {
  Learner(PreTermSign sign, bool batched)
      : WatchedSmallExpert({.dt_ms = kDt, .seed = 9, .max_delay_ms = 12.0}, long_delay_input(), {.pre_sign = sign}) {
    plastic.set_batched_learning(batched);
  }

  // Presentations of 80 ms with learning toggled at fixed steps inside them, then 20 ms of rest,
  // stepped one step a call or run from one toggle to the next.
  void run(bool step_by_step) {
    std::vector<float> rates(kInputs);
    for (Index i = 0; i < kInputs; ++i) rates[i] = 90.f + float(i % 7) * 12.f;
    test_support::run_toggled(*this,
                              {.rates = rates,
                               .toggles = {5, 41, 42, 77, 300, 301, 333, 590, 800, 1000},
                               .input_off = 800,
                               .starts_with_learning_off = 1,
                               .rotate_by = 3},
                              step_by_step);
  }
};

class BatchedLearning : public ::testing::TestWithParam<std::tuple<PreTermSign, bool>> {};

TEST_P(BatchedLearning, GivesTheBitsOfTheStepByStepPath) {
  const auto [sign, step_by_step] = GetParam();
  Learner batched(sign, true), stepped(sign, false);
  ASSERT_TRUE(batched.plastic.batches_learning());
  ASSERT_FALSE(stepped.plastic.batches_learning());
  SynapseMatrix untrained = batched.plastic.matrix();
  normalise_incoming(untrained, 40.0);
  batched.run(step_by_step);
  stepped.run(step_by_step);

  // Batches are 128 steps: most of the excitatory spikes fall inside one and are put right there.
  test_support::expect_same_learning(batched, stepped, 100, untrained);
}

INSTANTIATE_TEST_SUITE_P(PreTermAndRuns, BatchedLearning,
                         ::testing::Combine(::testing::Values(PreTermSign::Potentiate, PreTermSign::Depress),
                                            ::testing::Bool()));

TEST(BatchedLearning, IsChosenOnlyWhereEverySourceReachesEveryTargetOnce) {
  Partition p({.dt_ms = kDt, .max_delay_ms = 12.0});
  auto& source = p.add_population<PoissonSource>("source", 3);
  auto& target = p.add_population<LifCond>("target", 4);
  Eigen::MatrixXf delays = Eigen::MatrixXf::Constant(3, 4, 1.0f);
  delays(1, 2) = 0.5f;
  const Eigen::MatrixXf w = Eigen::MatrixXf::Constant(3, 4, 0.5f);
  EXPECT_TRUE(p.connect(source, target, "ge", Dense{w, delays}, TraceStdp{}).batches_learning());
  // One delay per source: delivered as whole rows, which batch nothing.
  EXPECT_FALSE(p.connect(source, target, "ge", Dense{w}, TraceStdp{}).batches_learning());
  EXPECT_FALSE(p.connect(source, target, "ge", Dense{w, delays}).batches_learning());  // static weights

  // A sparse projection: some source misses some target.
  auto& sparse = p.connect(source, target, "ge", Sparse{{0, 1, 1, 2}, {1, 3}, {0.5f, 0.5f}, {1.0f, 2.0f}}, TraceStdp{});
  EXPECT_FALSE(sparse.batches_learning());
  EXPECT_THAT(message_of<ParameterError>([&] { sparse.set_batched_learning(true); }),
              AllOf(HasSubstr("source -> target"), HasSubstr("every source connected to every target once")));
  auto& dense = p.connect(source, target, "ge", Dense{w, delays}, TraceStdp{});
  p.run(1.0);
  EXPECT_THROW(dense.set_batched_learning(false), Error);  // after the first step
}

}  // namespace

namespace {

// The rule's side of batched learning: the increment a batch gives for each of its steps and
// targets is the one begin_step gives at that step, for targets that never spiked, spiked long
// ago, spiked just before the batch, and one that spikes inside it (on_post moves its offset).
TEST(TraceStdpBatch, GivesTheIncrementsOfEachStep) {
  std::vector<Synapse> synapses;
  for (Index j = 0; j < 4; ++j) synapses.push_back({0, j, 0.5f, 0});
  SynapseMatrix m(1, 4, synapses);
  const TimeGrid time(kDt);
  TraceStdp batched, stepped;
  batched.attach(m, time);
  stepped.attach(m, time);
  for (TraceStdp* rule : {&batched, &stepped}) {
    rule->on_post(m, 1, 100);    // long before the batch: its increment has decayed to zero
    rule->on_post(m, 2, 19900);  // 100 steps before
  }
  constexpr Step kFirst = 20000, kSteps = 64, kSpike = kFirst + 23;
  const TargetIncrements batch = batched.begin_batch(m, kFirst, kSteps);
  std::vector<float> before_spike;  // target 3's, read before its spike corrects them
  for (Step slot = 0; slot <= kSpike - kFirst; ++slot) before_spike.push_back(batch.at(3, slot));
  batched.on_post(m, 3, kSpike);
  for (Step slot = 0; slot < kSteps; ++slot) {
    const Step step = kFirst + slot;
    const float* expected = stepped.begin_step(m, StepContext{.step = step, .learning = true}).increment;
    for (Index j = 0; j < 4; ++j) {
      const float got = j == 3 && step <= kSpike ? before_spike[static_cast<std::size_t>(slot)] : batch.at(j, slot);
      EXPECT_EQ(std::bit_cast<std::uint32_t>(got), std::bit_cast<std::uint32_t>(expected[j])) << "target " << j << ", slot " << slot;
    }
    if (step == kSpike) stepped.on_post(m, 3, kSpike);
  }
  EXPECT_EQ(batch.at(0, 0), 0.f);                    // never spiked
  EXPECT_EQ(batch.at(1, kSteps - 1), 0.f);           // spiked 19,900 steps before
  EXPECT_GT(batch.at(2, 0), batch.at(2, kSteps - 1));  // decaying from 100 steps after its spike
  EXPECT_GT(batch.at(3, 24), 0.f);                   // the step after its spike in the batch
}

// Batched learning packs a synapse's delay and target into 16 bits (target ids take the bits
// of the largest one): 600 targets leave 6 bits, delays up to 63 steps.
TEST(BatchedLearning, NeedsTargetsAndDelaysInSixteenBits) {
  Partition p({.dt_ms = kDt, .max_delay_ms = 12.0});
  auto& source = p.add_population<PoissonSource>("source", 2);
  auto& target = p.add_population<LifCond>("target", 600);
  const Eigen::MatrixXf w = Eigen::MatrixXf::Constant(2, 600, 0.5f);
  Eigen::MatrixXf fits = Eigen::MatrixXf::Zero(2, 600), too_long = fits;
  fits(1, 7) = 6.3f;       // 63 steps
  too_long(1, 7) = 6.4f;   // 64 steps
  EXPECT_TRUE(p.connect(source, target, "ge", Dense{w, fits}, TraceStdp{}).batches_learning());
  auto& refused = p.connect(source, target, "ge", Dense{w, too_long}, TraceStdp{});
  EXPECT_FALSE(refused.batches_learning());
  EXPECT_THAT(message_of<ParameterError>([&] { refused.set_batched_learning(true); }), HasSubstr("16 bits"));
}

}  // namespace
