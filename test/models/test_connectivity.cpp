// What each connectivity delivers, and how many synaptic events it counts: one pre-synaptic
// spike reaching one target neuron is one event.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "../support/input_probe.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::InputProbe;

constexpr double kDt = 0.1;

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

}  // namespace
