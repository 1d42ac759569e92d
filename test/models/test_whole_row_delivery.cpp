// Whole-row delivery (MatrixProjection, a dense projection with one delay per source) against the
// synapse-by-synapse path on the same network: a small expert (Poisson inputs -> adaptive LIF <->
// LIF, trace STDP of both signs), learning switched on and off while spikes are in flight, weight
// normalisation between presentations. The two paths must give the same bits: every spike, every
// weight, every trace and the event count.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <tuple>
#include <utility>
#include <vector>

#include "../support/error_message.hpp"
#include "../support/float_bits.hpp"
#include "../support/input_probe.hpp"
#include "../support/same_learning.hpp"
#include "../support/small_expert.hpp"
#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::float_bits;
using neuroshard::test_support::kDt;
using neuroshard::test_support::message_of;
using ::testing::HasSubstr;

constexpr Index kInputs = test_support::SmallExpert::kInputs, kNeurons = test_support::SmallExpert::kNeurons;

// The small expert on per-source delays, delivered as whole rows or synapse by synapse.
struct Delivered : test_support::WatchedSmallExpert {
  Delivered(const Dense& connectivity, PreTermSign sign, bool whole_rows)
      : WatchedSmallExpert({.dt_ms = kDt, .seed = 5, .max_delay_ms = 4.0}, connectivity, {.pre_sign = sign}) {
    plastic.set_whole_row_delivery(whole_rows);
  }

  // Presentations of 60 ms with learning toggled at fixed steps inside them, then 20 ms of rest,
  // stepped one step per call or run from one toggle to the next (the whole-row path defers its
  // post-synaptic updates over a run and settles them at its end).
  void run(bool step_by_step) {
    std::vector<float> rates(kInputs);
    for (Index i = 0; i < kInputs; ++i) rates[i] = 40.f + float(i % 9) * 6.f;
    test_support::run_toggled(*this,
                              {.rates = rates,
                               .toggles = {7, 13, 14, 150, 333, 334, 335, 520, 600, 800},
                               .input_off = 600,
                               .starts_with_learning_off = 2,
                               .rotate_by = 5},
                              step_by_step);
  }
};

class WholeRowDelivery : public ::testing::TestWithParam<std::tuple<PreTermSign, bool>> {};

TEST_P(WholeRowDelivery, GivesTheBitsOfTheSynapseBySynapsePath) {
  const auto [sign, step_by_step] = GetParam();
  const Dense connectivity = test_support::small_expert_input(11, 3, true);
  Delivered rows(connectivity, sign, true), synapses(connectivity, sign, false);
  ASSERT_TRUE(rows.plastic.delivers_whole_rows());
  ASSERT_FALSE(synapses.plastic.delivers_whole_rows());
  SynapseMatrix untrained = rows.plastic.matrix();
  normalise_incoming(untrained, 40.0);
  rows.run(step_by_step);
  synapses.run(step_by_step);
  EXPECT_TRUE(rows.plastic.rule().defers_post_to_rows());
  EXPECT_FALSE(synapses.plastic.rule().defers_post_to_rows());

  test_support::expect_same_learning(rows, synapses, 50, untrained);
}

INSTANTIATE_TEST_SUITE_P(PreTermAndRuns, WholeRowDelivery,
                         ::testing::Combine(::testing::Values(PreTermSign::Potentiate, PreTermSign::Depress),
                                            ::testing::Bool()));

TEST(WholeRowDelivery, IsChosenOnlyForRowsOfEveryTargetWithOneDelay) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<PoissonSource>("source", 3);
  auto& target = p.add_population<LifCond>("target", 4);
  const Eigen::MatrixXf w = Eigen::MatrixXf::Constant(3, 4, 0.5f);
  EXPECT_TRUE(p.connect(source, target, "ge", Dense{w, {}, 1.0}).delivers_whole_rows());
  EXPECT_TRUE(p.connect(source, target, "ge", Dense{w}, TraceStdp{}).delivers_whole_rows());
  Eigen::MatrixXf per_synapse = Eigen::MatrixXf::Constant(3, 4, 1.0f);
  per_synapse(1, 2) = 0.5f;
  auto& mixed = p.connect(source, target, "ge", Dense{w, per_synapse}, TraceStdp{});
  EXPECT_FALSE(mixed.delivers_whole_rows());
  EXPECT_THAT(message_of<ParameterError>([&] { mixed.set_whole_row_delivery(true); }),
              HasSubstr("one delay per source"));
  // Source 0 misses target 3: not a whole row.
  auto& sparse = p.connect(source, target, "ge", Sparse{{0, 3, 7, 11}, {0, 1, 2, 0, 1, 2, 3, 0, 1, 2, 3},
                                                        std::vector<float>(11, 0.5f)});
  EXPECT_FALSE(sparse.delivers_whole_rows());
}

TEST(WholeRowDelivery, PathIsChosenBeforeTheFirstStep) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<PoissonSource>("source", 3);
  auto& target = p.add_population<LifCond>("target", 4);
  auto& projection = p.connect(source, target, "ge", Dense{Eigen::MatrixXf::Constant(3, 4, 0.5f)}, TraceStdp{});
  projection.set_whole_row_delivery(false);
  projection.set_whole_row_delivery(true);
  p.step();
  EXPECT_THAT(message_of<ParameterError>([&] { projection.set_whole_row_delivery(false); }),
              HasSubstr("before the first step"));
}

}  // namespace

// Rows that arrive in one step are summed oldest spike first, whichever mode delivers them and
// whether rows are whole or not: 1 + 2^-24 rounds back to 1, so (1 + 2^-24) + 2^-24 = 1, while the
// two small weights summed first would give 1 + 2^-23.
TEST(WholeRowDelivery, SumsTheRowsOfOneStepOldestSpikeFirst) {
  const float tiny = std::ldexp(1.f, -24);
  Eigen::MatrixXf weights(3, 2);
  weights << 1.f, 1.f,  //
      tiny, tiny,       //
      tiny, tiny;
  Eigen::MatrixXf delays_ms(3, 2);  // sources 0, 1, 2 fire at steps 1, 2, 3 and all arrive at step 3
  delays_ms << 0.2f, 0.2f,          //
      0.1f, 0.1f,                   //
      0.f, 0.f;
  const SpikeListSource::Parameters script{{{1 * kDt, 0}, {2 * kDt, 1}, {3 * kDt, 2}}};
  TraceStdp::Parameters frozen;  // learning mode with weights that do not move
  frozen.nu_pre = 0;
  frozen.nu_post = 0;
  for (const bool whole_rows : {true, false})
    for (const bool learning : {true, false}) {
      Partition p({.dt_ms = kDt});
      auto& source = p.add_population<SpikeListSource>("source", 3, script);
      auto& probe = p.add_population<test_support::InputProbe>("probe", 2);
      auto& projection = p.connect(source, probe, "in", Dense{weights, delays_ms}, TraceStdp{frozen});
      projection.set_whole_row_delivery(whole_rows);
      auto& in = p.monitor_state(probe, "in", {0, 1});
      p.set_learning(learning);
      p.run_steps(5);
      for (std::size_t target = 0; target < 2; ++target) {
        EXPECT_EQ(in.at(3, target) - 1.0, 0.0)
            << "whole rows " << whole_rows << ", learning " << learning << ", target " << target;
        EXPECT_EQ(in.at(2, target), 0.f);
      }
      EXPECT_EQ(projection.events(), 6u);
    }
}

// Rows that arrive in one step are summed oldest spike first, whichever mode delivers them: with
// ~20 rows arriving a step, weights whose sizes span six decades (so that another order of a sum
// gives other bits) and learning switched on and off with spikes in flight, the input each target
// receives on every step is the same float on both paths.
TEST(WholeRowDelivery, SumsManyRowsOfOneStepAsTheSynapsePathDoes) {
  constexpr Index kSources = 200, kTargets = 5;
  Eigen::MatrixXf weights(kSources, kTargets), delays_ms(kSources, kTargets);
  std::vector<float> rates(kSources);
  RandomStream draw(3, {1});
  for (Index i = 0; i < kSources; ++i) {
    const float delay = float(draw.next_u64() % 20) * float(kDt);
    for (Index t = 0; t < kTargets; ++t) {
      weights(i, t) = float(std::ldexp(1.0 + draw.uniform(), -int(draw.next_u64() % 20)));
      delays_ms(i, t) = delay;
    }
    rates[i] = 500.f + float(i % 11) * 100.f;
  }
  TraceStdp::Parameters frozen;  // learning mode with weights that do not move
  frozen.nu_pre = 0;
  frozen.nu_post = 0;
  std::vector<std::vector<std::uint32_t>> received;
  for (const bool whole_rows : {true, false}) {
    Partition p({.dt_ms = kDt, .seed = 9, .max_delay_ms = 2.0});
    auto& source = p.add_population<PoissonSource>("source", kSources);
    auto& probe = p.add_population<test_support::InputProbe>("probe", kTargets);
    auto& projection = p.connect(source, probe, "in", Dense{weights, delays_ms}, TraceStdp{frozen});
    projection.set_whole_row_delivery(whole_rows);
    auto& in = p.monitor_state(probe, "in", {0, 1, 2, 3, 4});
    source.state().set_rates(rates);
    for (const bool learning : {true, false, true, false}) {
      p.set_learning(learning);
      p.run_steps(150);
    }
    std::vector<std::uint32_t> bits;
    for (std::size_t step = 0; step < 600; ++step)
      for (Index t = 0; t < kTargets; ++t) bits.push_back(std::bit_cast<std::uint32_t>(float(in.at(step, t))));
    received.push_back(std::move(bits));
    EXPECT_GT(projection.events(), 600u * 15 * kTargets) << "the test needs many rows arriving a step";
  }
  EXPECT_EQ(received[0], received[1]);
}
