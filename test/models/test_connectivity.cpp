// What each connectivity delivers, and how many synaptic events it counts: one pre-synaptic
// spike reaching one target neuron is one event.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "../support/time_step.hpp"
#include "../support/input_probe.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::InputProbe;

using neuroshard::test_support::kDt;

struct Fired {
  Step step;
  std::vector<Index> sources;
};

SpikeListSource::Parameters spike_list(const std::vector<Fired>& script) {
  SpikeListSource::Parameters p;
  for (const Fired& f : script)
    for (Index s : f.sources) p.spikes.push_back({f.step * kDt, s});
  return p;
}

std::vector<Index> all_of(const PopulationBase& p) {
  std::vector<Index> ids(p.size());
  for (Index i = 0; i < ids.size(); ++i) ids[i] = i;
  return ids;
}

TEST(Connectivity, OneToOneDeliversToThePartnerOnly) {
  const std::vector<Fired> script{{3, {1, 4}}, {7, {0, 1, 2, 3, 4, 5}}, {9, {5}}};
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 6, spike_list(script));
  auto& probe = p.add_population<InputProbe>("probe", 6);
  auto& projection = p.connect(source, probe, "in", OneToOne{10.4f});
  auto& in = p.monitor_state(probe, "in", all_of(probe));
  p.run_steps(12);
  EXPECT_EQ(projection.synapse_count(), 6u);
  for (Step s = 0; s < 12; ++s)
    for (Index j = 0; j < 6; ++j) {
      bool fired = false;
      for (const Fired& f : script)
        if (f.step == s) fired = std::find(f.sources.begin(), f.sources.end(), j) != f.sources.end();
      EXPECT_EQ(in.at(s, j), fired ? 10.4f : 0.f) << "step " << s << ", target " << j;
    }
  EXPECT_EQ(projection.events(), 2u + 6u + 1u);
  EXPECT_EQ(p.synaptic_events(), 9u);
}

TEST(Connectivity, AllToAllButSelfDeliversToEveryOtherNeuron) {
  const std::vector<Fired> script{{2, {0, 2}}, {5, {4}}, {6, {0, 1, 2, 3, 4}}};
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 5, spike_list(script));
  auto& probe = p.add_population<InputProbe>("probe", 5);
  auto& projection = p.connect(source, probe, "in", AllToAllButSelf{17.0f});
  auto& in = p.monitor_state(probe, "in", all_of(probe));
  p.run_steps(8);
  EXPECT_EQ(projection.synapse_count(), 20u);
  // Step 2: sources 0 and 2 fire; each target receives one w per firing source other than itself.
  const float expected_step2[5] = {17, 34, 17, 34, 34};
  const float expected_step5[5] = {17, 17, 17, 17, 0};
  for (Index j = 0; j < 5; ++j) {
    EXPECT_EQ(in.at(2, j), expected_step2[j]) << "target " << j;
    EXPECT_EQ(in.at(5, j), expected_step5[j]) << "target " << j;
    EXPECT_EQ(in.at(6, j), 4 * 17.0f) << "target " << j;
    for (Step s : {0, 1, 3, 4, 7}) EXPECT_EQ(in.at(s, j), 0.f) << "step " << s;
  }
  EXPECT_EQ(projection.events(), 2u * 4 + 1u * 4 + 5u * 4);
}

TEST(Connectivity, DenseDeliversEachSourcesRowAndCountsOnArrival) {
  Eigen::MatrixXf weights(3, 2);
  weights << 1, 2,  //
             3, 4,  //
             5, 6;
  Eigen::MatrixXf delays = Eigen::MatrixXf::Zero(3, 2);
  delays(2, 1) = 1.0f;  // 10 steps
  const std::vector<Fired> script{{1, {0, 2}}, {4, {1}}, {15, {2}}};
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 3, spike_list(script));
  auto& probe = p.add_population<InputProbe>("probe", 2);
  auto& projection = p.connect(source, probe, "in", Dense{weights, delays});
  auto& in = p.monitor_state(probe, "in", all_of(probe));
  p.run_steps(20);  // the step-15 spike of source 2 reaches target 1 at step 25: not yet
  EXPECT_EQ(projection.synapse_count(), 6u);
  EXPECT_EQ(in.at(1, 0), 1.f + 5.f);
  EXPECT_EQ(in.at(1, 1), 2.f);
  EXPECT_EQ(in.at(11, 1), 6.f);
  EXPECT_EQ(in.at(4, 0), 3.f);
  EXPECT_EQ(in.at(4, 1), 4.f);
  EXPECT_EQ(in.at(15, 0), 5.f);
  EXPECT_EQ(in.at(15, 1), 0.f);
  // Arrived: step 1 (3 events), step 4 (2), step 11 (1), step 15 (1).
  EXPECT_EQ(projection.events(), 7u);
  p.run_steps(10);
  EXPECT_EQ(projection.events(), 8u);
}

TEST(Connectivity, SynapticEventsSumOverProjections) {
  // Sparse (3 synapses) + OneToOne + AllToAllButSelf from the same source, two spikes.
  const std::vector<Fired> script{{0, {0}}, {2, {1}}};
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 3, spike_list(script));
  auto& probe = p.add_population<InputProbe>("probe", 3);
  auto& sparse = p.connect(source, probe, "in", Sparse{{0, 2, 3, 3}, {1, 2, 0}, {0.5f, 0.25f, 2.f}});
  auto& one = p.connect(source, probe, "in", OneToOne{1.f});
  auto& lateral = p.connect(source, probe, "in", AllToAllButSelf{0.125f});
  auto& in = p.monitor_state(probe, "in", all_of(probe));
  p.run_steps(4);
  EXPECT_EQ(sparse.events(), 2u + 1u);
  EXPECT_EQ(one.events(), 2u);
  EXPECT_EQ(lateral.events(), 4u);
  EXPECT_EQ(p.synaptic_events(), 9u);
  // Every projection adds into the same port.
  EXPECT_EQ(in.at(0, 0), 1.f);
  EXPECT_EQ(in.at(0, 1), 0.5f + 0.125f);
  EXPECT_EQ(in.at(0, 2), 0.25f + 0.125f);
  EXPECT_EQ(in.at(2, 0), 2.f + 0.125f);
  EXPECT_EQ(in.at(2, 1), 1.f);
  EXPECT_EQ(in.at(2, 2), 0.125f);
}

TEST(Connectivity, PlasticProjectionCountsEventsWithAndWithoutLearning) {
  const std::vector<Fired> script{{1, {0, 1}}, {3, {1}}};
  for (bool learning : {false, true}) {
    Partition p({.dt_ms = kDt});
    auto& source = p.add_population<SpikeListSource>("source", 2, spike_list(script));
    auto& probe = p.add_population<InputProbe>("probe", 4);
    auto& projection = p.connect(source, probe, "in", Dense{Eigen::MatrixXf::Constant(2, 4, 0.5f)}, TraceStdp{});
    p.set_learning(learning);
    p.run_steps(5);
    EXPECT_EQ(projection.events(), 3u * 4) << "learning " << learning;
  }
}

// A plastic projection delivers the same inputs and counts the same events on arrival whether
// learning is on, off, or switched while spikes are in flight (the rule's rates are 0 here so
// that the weights stay put and every pattern must give the static answer).
// Delays per synapse (delivered synapse by synapse) or per source (delivered as whole rows).
void expect_consistent_across_learning_switches(const Eigen::MatrixXf& delays_ms, bool whole_rows) {
  Eigen::MatrixXf weights(3, 4);
  weights << 1, 2, 4, 8,  //
             16, 32, 64, 128,  //
             256, 512, 1024, 2048;
  const std::vector<Fired> script{{0, {0, 2}}, {3, {1}}, {5, {0, 1, 2}}, {12, {2}}, {18, {0}}, {19, {1}}, {33, {0, 1, 2}}};
  const Step steps = 60;
  // Expected input and cumulative event count after every step, from the definition.
  std::vector<std::vector<float>> expected_input(steps, std::vector<float>(4, 0.f));
  std::vector<std::uint64_t> expected_events(steps, 0);
  for (const Fired& f : script)
    for (Index i : f.sources)
      for (Index j = 0; j < 4; ++j) {
        const Step arrival = f.step + Step(std::llround(delays_ms(i, j) / kDt));
        if (arrival >= steps) continue;
        expected_input[arrival][j] += weights(i, j);
        for (Step s = arrival; s < steps; ++s) ++expected_events[s];
      }
  TraceStdp::Parameters frozen;
  frozen.nu_pre = 0;
  frozen.nu_post = 0;
  frozen.w_max = 1e4;
  // Learning on/off per step: always off, always on, and switches with spikes in flight.
  const std::vector<std::vector<int>> patterns{
      {}, {0}, {4, 14, 20, 35}, {0, 2, 6, 7, 13, 19, 21, 34, 36}, {1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29}};
  for (std::size_t pattern = 0; pattern < patterns.size(); ++pattern) {
    Partition p({.dt_ms = kDt});
    auto& source = p.add_population<SpikeListSource>("source", 3, spike_list(script));
    auto& probe = p.add_population<InputProbe>("probe", 4);
    auto& projection = p.connect(source, probe, "in", Dense{weights, delays_ms}, TraceStdp{frozen});
    ASSERT_EQ(projection.delivers_whole_rows(), whole_rows);
    auto& in = p.monitor_state(probe, "in", all_of(probe));
    bool learning = false;
    for (Step s = 0; s < steps; ++s) {
      for (int toggle : patterns[pattern])
        if (toggle == s) learning = !learning;
      p.set_learning(learning);
      p.step();
      for (Index j = 0; j < 4; ++j)
        ASSERT_EQ(in.at(std::size_t(s), j), expected_input[s][j]) << "pattern " << pattern << ", step " << s << ", target " << j;
      ASSERT_EQ(projection.events(), expected_events[s]) << "pattern " << pattern << ", step " << s;
    }
  }
}

TEST(Connectivity, PlasticProjectionIsConsistentAcrossLearningSwitches) {
  Eigen::MatrixXf delays_ms(3, 4);
  delays_ms << 0.0f, 0.3f, 1.0f, 2.0f,  //
               0.1f, 0.1f, 0.0f, 1.5f,  //
               2.0f, 0.0f, 0.7f, 0.2f;
  expect_consistent_across_learning_switches(delays_ms, false);
}

TEST(Connectivity, WholeRowProjectionIsConsistentAcrossLearningSwitches) {
  Eigen::MatrixXf delays_ms(3, 4);
  delays_ms << 0.0f, 0.0f, 0.0f, 0.0f,  //
               1.5f, 1.5f, 1.5f, 1.5f,  //
               0.7f, 0.7f, 0.7f, 0.7f;
  expect_consistent_across_learning_switches(delays_ms, true);
}

}  // namespace
