// Synaptic delays and the spike queue: a spike emitted at step t through a synapse of delay d is
// added to the target's port at exactly step t + d (d = 0: within the same step, after the
// threshold), for uniform and per-synapse delays, over runs much longer than the queue.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "../support/time_step.hpp"
#include "../support/input_probe.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using ::testing::HasSubstr;
using test_support::InputProbe;

using neuroshard::test_support::kDt;

struct Emission {
  Step step;
  Index source;
};
struct Link {
  Index source, target;
  float weight;
  Step delay_steps;
};
using Arrivals = std::map<std::pair<Step, Index>, double>;  // (step, target) -> summed input

// What should arrive, computed straight from the definition: every emission of a source reaches
// each of its synapses' targets delay steps later.
Arrivals expected_arrivals(const std::vector<Emission>& emissions, const std::vector<Link>& links, Step steps) {
  Arrivals a;
  for (const Emission& e : emissions)
    for (const Link& l : links)
      if (l.source == e.source && e.step + l.delay_steps < steps) a[{e.step + l.delay_steps, l.target}] += l.weight;
  return a;
}

SpikeListSource::Parameters spike_list(const std::vector<Emission>& emissions) {
  SpikeListSource::Parameters p;
  for (const Emission& e : emissions) p.spikes.push_back({e.step * kDt, e.source});
  return p;
}

// Runs `steps` steps with the probe monitored; returns every non-zero input as (step, target).
Arrivals observed_arrivals(Partition& partition, PopulationBase& probe, Step steps) {
  std::vector<Index> all(probe.size());
  for (Index i = 0; i < all.size(); ++i) all[i] = i;
  auto& trace = partition.monitor_state(probe, "in", all);
  partition.run_steps(steps);
  Arrivals a;
  for (std::size_t s = 0; s < trace.steps_recorded(); ++s)
    for (Index i = 0; i < all.size(); ++i)
      if (trace.at(s, i) != 0.0) a[{Step(s), i}] = trace.at(s, i);
  return a;
}

void expect_same_arrivals(const Arrivals& observed, const Arrivals& expected) {
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(observed.size(), expected.size());
  for (const auto& [key, value] : expected) {
    auto it = observed.find(key);
    if (it == observed.end()) {
      ADD_FAILURE() << "nothing arrived at step " << key.first << " on target " << key.second;
      continue;
    }
    EXPECT_FLOAT_EQ(it->second, value) << "step " << key.first << ", target " << key.second;
  }
  for (const auto& [key, value] : observed)
    if (!expected.count(key)) ADD_FAILURE() << "unexpected input " << value << " at step " << key.first << " on target " << key.second;
}

TEST(Delays, UniformDelayArrivesAtEmissionPlusDelay) {
  const std::vector<Emission> emissions{{5, 0}, {40, 0}, {41, 0}};
  for (Step d : {0, 1, 2, 7, 25, 250}) {
    Partition partition({.dt_ms = kDt, .max_delay_ms = 25.0});
    auto& source = partition.add_population<SpikeListSource>("source", 1, spike_list(emissions));
    auto& dense = partition.add_population<InputProbe>("dense", 1);
    auto& sparse = partition.add_population<InputProbe>("sparse", 1);
    auto& one = partition.add_population<InputProbe>("one_to_one", 1);
    partition.connect(source, dense, "in", Dense{Eigen::MatrixXf::Constant(1, 1, 0.75f), {}, d * kDt});
    partition.connect(source, sparse, "in", Sparse{{0, 1}, {0}, {0.75f}, {}, d * kDt});
    partition.connect(source, one, "in", OneToOne{0.75f, d * kDt});
    std::vector<Index> only{0};
    auto& dense_trace = partition.monitor_state(dense, "in", only);
    auto& sparse_trace = partition.monitor_state(sparse, "in", only);
    auto& one_trace = partition.monitor_state(one, "in", only);
    const Step steps = 400;
    partition.run_steps(steps);
    for (Step s = 0; s < steps; ++s) {
      const bool arrives = s == 5 + d || s == 40 + d || s == 41 + d;
      const double expected = arrives ? 0.75 : 0.0;
      ASSERT_EQ(dense_trace.at(s, 0), expected) << "Dense, delay " << d << " steps, step " << s;
      ASSERT_EQ(sparse_trace.at(s, 0), expected) << "Sparse, delay " << d << " steps, step " << s;
      ASSERT_EQ(one_trace.at(s, 0), expected) << "OneToOne, delay " << d << " steps, step " << s;
    }
  }
}

TEST(Delays, ZeroDelayIsDeliveredWithinTheSameStep) {
  Partition partition({.dt_ms = kDt});
  auto& source = partition.add_population<SpikeListSource>("source", 1, {{{1.2, 0}}});  // step 12
  auto& target = partition.add_population<LifCond>("target", 1);
  partition.connect(source, target, "ge", OneToOne{0.4f});
  auto& ge = partition.monitor_state(target, "ge", {0});
  partition.run_steps(12);
  EXPECT_EQ(target.state().ge[0], 0.f);
  partition.step();  // step 12: the source fires and its spike is added before the step ends
  EXPECT_EQ(target.state().ge[0], 0.4f);
  EXPECT_EQ(ge.at(12, 0), 0.4f);
  EXPECT_EQ(ge.at(11, 0), 0.0);
}

TEST(Delays, PerSynapseDelaysInOneDenseProjection) {
  // Two sources, five targets, every synapse its own delay (ms).
  Eigen::MatrixXf delays_ms(2, 5), weights(2, 5);
  delays_ms << 0.0f, 0.1f, 0.5f, 1.2f, 2.5f,  //
               2.5f, 0.0f, 0.3f, 0.3f, 1.0f;
  weights << 0.1f, 0.2f, 0.3f, 0.4f, 0.5f,  //
             1.0f, 2.0f, 3.0f, 4.0f, 5.0f;
  const Step delay_steps[2][5] = {{0, 1, 5, 12, 25}, {25, 0, 3, 3, 10}};
  const std::vector<Emission> emissions{{3, 0}, {3, 1}, {10, 1}, {30, 0}, {31, 0}, {60, 1}};
  std::vector<Link> links;
  for (Index i = 0; i < 2; ++i)
    for (Index j = 0; j < 5; ++j) links.push_back({i, j, weights(i, j), delay_steps[i][j]});
  const Step steps = 120;

  Partition partition({.dt_ms = kDt, .max_delay_ms = 2.5});
  auto& source = partition.add_population<SpikeListSource>("source", 2, spike_list(emissions));
  auto& probe = partition.add_population<InputProbe>("probe", 5);
  auto& projection = partition.connect(source, probe, "in", Dense{weights, delays_ms});
  EXPECT_EQ(projection.max_delay_steps(), 25);
  expect_same_arrivals(observed_arrivals(partition, probe, steps), expected_arrivals(emissions, links, steps));
}

TEST(Delays, PerSynapseDelaysInOneSparseProjection) {
  // Three sources in CSR form with uneven rows (source 1 has no synapse) and a duplicate pair.
  const std::vector<std::uint32_t> row_offsets{0, 3, 3, 7};
  const std::vector<Index> targets{0, 2, 3, 1, 3, 3, 0};
  const std::vector<float> weights{0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f};
  const std::vector<float> delays_ms{0.4f, 0.0f, 1.9f, 0.7f, 0.0f, 2.0f, 0.4f};
  std::vector<Link> links;
  for (Index i = 0; i < 3; ++i)
    for (std::uint32_t k = row_offsets[i]; k < row_offsets[i + 1]; ++k)
      links.push_back({i, targets[k], weights[k], Step(std::llround(delays_ms[k] / kDt))});
  const std::vector<Emission> emissions{{0, 0}, {0, 2}, {4, 1}, {15, 2}, {16, 0}, {35, 2}, {36, 2}};
  const Step steps = 100;

  Partition partition({.dt_ms = kDt, .max_delay_ms = 2.0});
  auto& source = partition.add_population<SpikeListSource>("source", 3, spike_list(emissions));
  auto& probe = partition.add_population<InputProbe>("probe", 4);
  partition.connect(source, probe, "in", Sparse{row_offsets, targets, weights, delays_ms});
  expect_same_arrivals(observed_arrivals(partition, probe, steps), expected_arrivals(emissions, links, steps));
}

TEST(Delays, SparseWithAsManySynapsesAsDenseButUnevenRows) {
  // 3 sources x 1 target and 3 synapses, but source 0 reaches the target twice and source 1 not at
  // all: the rows are not whole, and no spike may deliver another source's synapses.
  const std::vector<std::uint32_t> row_offsets{0, 2, 2, 3};
  const std::vector<Index> targets{0, 0, 0};
  const std::vector<float> weights{1.0f, 2.0f, 4.0f};
  const std::vector<Link> links{{0, 0, 1.0f, 1}, {0, 0, 2.0f, 1}, {2, 0, 4.0f, 1}};
  const std::vector<Emission> emissions{{0, 0}, {5, 1}, {10, 2}};
  const Step steps = 20;

  Partition partition({.dt_ms = kDt});
  auto& source = partition.add_population<SpikeListSource>("source", 3, spike_list(emissions));
  auto& probe = partition.add_population<InputProbe>("probe", 1);
  partition.connect(source, probe, "in", Sparse{row_offsets, targets, weights, {}, kDt});
  expect_same_arrivals(observed_arrivals(partition, probe, steps), expected_arrivals(emissions, links, steps));
}

TEST(Delays, SpikeQueueWrapsAroundOverLongRuns) {
  // A queue of max_delay_ms = 1 ms holds 11 steps; 2000 steps wrap it ~180 times. Old slots must
  // never be delivered again, and delays up to the queue length must still land exactly.
  std::vector<Emission> emissions;
  for (Step t = 0; t < 2000; t += 7) emissions.push_back({t, Index(t % 3)});
  for (Step t : {11, 12, 22, 1990, 1999}) emissions.push_back({t, 1});
  const std::vector<std::uint32_t> row_offsets{0, 2, 4, 6};
  const std::vector<Index> targets{0, 1, 1, 2, 0, 2};
  const std::vector<float> weights{1.0f, 2.0f, 4.0f, 8.0f, 16.0f, 32.0f};
  const std::vector<float> delays_ms{0.0f, 1.0f, 0.5f, 1.0f, 0.1f, 0.9f};
  std::vector<Link> links;
  for (Index i = 0; i < 3; ++i)
    for (std::uint32_t k = row_offsets[i]; k < row_offsets[i + 1]; ++k)
      links.push_back({i, targets[k], weights[k], Step(std::llround(delays_ms[k] / kDt))});
  const Step steps = 2010;

  Partition partition({.dt_ms = kDt, .max_delay_ms = 1.0});
  auto& source = partition.add_population<SpikeListSource>("source", 3, spike_list(emissions));
  auto& probe = partition.add_population<InputProbe>("probe", 3);
  partition.connect(source, probe, "in", Sparse{row_offsets, targets, weights, delays_ms});
  EXPECT_GE(source.history().depth(), 11u);  // the queue holds the longest delay's 11 steps
  expect_same_arrivals(observed_arrivals(partition, probe, steps), expected_arrivals(emissions, links, steps));
}

TEST(Delays, DelayLongerThanTheQueueIsRejectedNamingBoth) {
  Partition partition({.dt_ms = kDt, .max_delay_ms = 2.5});
  auto& source = partition.add_population<SpikeListSource>("source", 2);
  auto& target = partition.add_population<LifCond>("target", 2);
  const auto expect_rejected = [&](auto&& connect, const char* delay_text) {
    try {
      connect();
      ADD_FAILURE() << "a delay of " << delay_text << " was accepted with max_delay_ms = 2.5";
    } catch (const ParameterError& e) {
      EXPECT_THAT(e.what(), HasSubstr(delay_text));
      EXPECT_THAT(e.what(), HasSubstr("max_delay_ms = 2.5"));
      EXPECT_THAT(e.what(), HasSubstr("source -> target"));
    }
  };
  expect_rejected([&] { partition.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(2, 2), {}, 3.0}); }, "3 ms");
  Eigen::MatrixXf delays(2, 2);
  delays << 0.0f, 1.0f, 2.6f, 0.5f;  // one synapse too slow is enough
  expect_rejected([&] { partition.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(2, 2), delays}); }, "2.6 ms");
  expect_rejected([&] { partition.connect(source, target, "ge", OneToOne{1.0f, 7.5}); }, "7.5 ms");
  EXPECT_TRUE(partition.projections().empty());
  // The delay is named as the user wrote it, not as steps * dt in binary (12 * 0.1 = 1.2000000000000002).
  Partition short_queue({.dt_ms = kDt, .max_delay_ms = 1.0});
  auto& a = short_queue.add_population<SpikeListSource>("a", 1);
  auto& b = short_queue.add_population<LifCond>("b", 1);
  try {
    short_queue.connect(a, b, "ge", OneToOne{1.0f, 1.2});
    ADD_FAILURE() << "a delay of 1.2 ms was accepted with max_delay_ms = 1";
  } catch (const ParameterError& e) {
    EXPECT_THAT(e.what(), HasSubstr("delay of 1.2 ms"));
    EXPECT_THAT(e.what(), HasSubstr("max_delay_ms = 1 ms"));
  }
  // Exactly the queue length is fine.
  EXPECT_NO_THROW(partition.connect(source, target, "ge", OneToOne{1.0f, 2.5}));
}

}  // namespace
