// The hardware compiler end to end: experts in, a report out, the fixed-point experts runnable
// and their queries priced.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "neuroshard/core/random.hpp"
#include "neuroshard/hw/compile.hpp"

#include "../support/hw_expert_shape.hpp"
#include "../support/hw_forms.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

// Full-size synthetic experts (784 -> 400) from random smooth patterns.
std::vector<NamedExpert> experts(std::size_t count) {
  std::vector<NamedExpert> out;
  for (std::size_t e = 0; e < count; ++e) {
    RandomStream rng(11, {e});
    std::vector<std::vector<float>> prototypes(25, std::vector<float>(784));
    for (auto& p : prototypes) {
      const double fx = 1 + 3 * rng.uniform(), fy = 1 + 3 * rng.uniform(), phase = 6.283 * rng.uniform();
      for (std::size_t i = 0; i < 784; ++i)
        p[i] = float(0.5 + 0.5 * std::sin(fx * double(i % 28) / 28.0 * 6.283 + fy * double(i / 28) / 28.0 * 6.283 + phase));
    }
    SyntheticExpertOptions o;
    o.seed = 100 + e;
    out.push_back(test_support::named_expert(synthetic_expert(test_support::hw_expert_shape(), prototypes, o)));
    out.back().name = "expert" + std::to_string(e);
  }
  return out;
}

std::vector<std::vector<float>> queries(std::size_t count) {
  std::vector<std::vector<float>> rates;
  RandomStream rng(5, {1});
  for (std::size_t q = 0; q < count; ++q) {
    rates.emplace_back();
    for (std::size_t i = 0; i < 784; ++i) rates.back().push_back(float(64 * rng.uniform()));
  }
  return rates;
}

}  // namespace

TEST(Compile, TwoExpertsOnLoihi1) {
  const auto nets = experts(2);
  HardwareReport report = compile(nets, builtin_profile("loihi1"));
  ASSERT_EQ(report.experts.size(), 2u);
  // 7 excitatory cores (synapse memory) + 1 inhibitory core per expert, all on one chip.
  EXPECT_EQ(report.allocation.cores.size(), 16u);
  EXPECT_EQ(report.allocation.chips, 1);
  EXPECT_EQ(report.allocation.partitions[1].populations[1].limit, "synapse_memory_bits");
  const auto fixed = test_support::fixed_parts(report.experts[0].forms.fixed);
  EXPECT_EQ(fixed.dt_ms, 0.2);
  EXPECT_FALSE(fixed.report.populations[0].thresholds.representable);  // 8 per core of 58
  EXPECT_LE(fixed.report.populations[0].thresholds.max_abs_error_mv, 0.5);

  const std::vector<std::vector<float>> q = queries(2);
  const CostReport& cost = measure_queries(report, q, {100, 200, 100});
  EXPECT_EQ(cost.queries, 2u);
  EXPECT_EQ(cost.counts.steps, 2u * 1500u);  // 300 ms per query at 0.2 ms
  EXPECT_GT(cost.counts.input_spikes, 0u);
  EXPECT_GT(cost.counts.spikes, 0u);
  // Every input spike reaches 400 excitatory synapses in each of the two experts.
  EXPECT_GE(cost.counts.synaptic_ops, cost.counts.input_spikes * 400);
  EXPECT_EQ(cost.counts.neuron_updates_active + cost.counts.neuron_updates_inactive, 2u * 800u * cost.counts.steps);
  EXPECT_GT(cost.dynamic_energy_j(), 0.0);
  EXPECT_GT(cost.static_energy_j(), 0.0);
  EXPECT_GT(cost.latency_s(), cost.barrier_time_s);
  std::printf("%s\n", report.to_table().c_str());

  const auto j = nlohmann::json::parse(report.to_json().dump());
  EXPECT_EQ(j["profile"]["name"], "loihi1");
  EXPECT_EQ(j["experts"][0]["mapping"]["hw_dt_ms"], 0.2);
  EXPECT_EQ(j["allocation"]["total"]["cores"], 16);
  EXPECT_GT(j["queries"]["per_query"]["dynamic_energy_j"].get<double>(), 0.0);
  EXPECT_NE(report.to_table().find("split forced by"), std::string::npos);
}

TEST(Compile, ThresholdSplitPolicyKeepsEveryTheta) {
  const auto nets = experts(1);
  CompileOptions o;
  o.quantiser.thresholds = ThresholdPolicy::SplitCores;  // the allocation follows
  const HardwareReport report = compile(nets, builtin_profile("loihi1"), o);
  const auto& exc = report.allocation.partitions[0].populations[1];
  EXPECT_EQ(exc.cores.size(), 50u);  // 400 distinct thresholds, 8 per core
  EXPECT_EQ(exc.limit, "threshold_configurations");
  EXPECT_TRUE(report.experts[0].forms.fixed.report.populations[0].thresholds.representable);
}

TEST(Compile, Loihi2KeepsTheTimerAndEveryTheta) {
  const auto nets = experts(1);
  const HardwareReport report = compile(nets, builtin_profile("loihi2"));
  EXPECT_EQ(report.allocation.cores.size(), 5u);  // 4 excitatory + 1 inhibitory
  const auto fixed = test_support::fixed_parts(report.experts[0].forms.fixed);
  EXPECT_EQ(fixed.excitatory.holdoff_steps, 250);
  EXPECT_TRUE(fixed.report.populations[0].thresholds.representable);
}

namespace {

// Grey 28 x 28 pixels of Nordland summer images first, first + 10, ...
std::vector<std::vector<float>> nordland(std::size_t first, std::size_t count) {
  std::vector<std::vector<float>> images;
  for (std::size_t k = 0; k < count; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/nordland/summer/images-%05zu.png", first + 10 * k);
    cv::Mat image = cv::imread(std::string(NEUROSHARD_SHARED_DATA) + name, cv::IMREAD_GRAYSCALE);
    if (image.empty()) return {};
    cv::resize(image, image, {28, 28}, 0, 0, cv::INTER_LINEAR);
    images.emplace_back(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
  }
  return images;
}

}  // namespace

// One synthetic Nordland expert (as in test_expert_fidelity.cpp), 10 Nordland queries: the
// energy and time per query reported in docs/hardware.md.
TEST(Compile, NordlandExpertEnergyPerQuery) {
  const auto pixels = nordland(5000, 25);
  if (pixels.empty()) GTEST_SKIP() << "Nordland images not found under " << NEUROSHARD_SHARED_DATA;
  std::vector<std::vector<float>> prototypes, rates;
  double mean_rate = 0;
  for (const auto& p : pixels) {
    prototypes.emplace_back();
    for (float v : p) prototypes.back().push_back(v / 255.f);
  }
  for (std::size_t k = 0; k < 10; ++k) {
    rates.emplace_back();
    for (float v : pixels[k]) {
      rates.back().push_back(v / 4.f);
      mean_rate += v / 4.0 / (784.0 * 10);
    }
  }
  const NamedExpert expert = test_support::named_expert(synthetic_expert(test_support::hw_expert_shape(), prototypes));
  CompileOptions options;
  options.mapping.mean_input_rate_hz = mean_rate;
  HardwareReport report = compile(std::span<const NamedExpert>(&expert, 1), builtin_profile("loihi1"), options);
  const CostReport& cost = measure_queries(report, rates);
  std::printf("%s\n", cost.to_table().c_str());
  EXPECT_EQ(cost.counts.steps, 10u * 2500u);
  // Every compartment has work every step: a bias or a resting potential above reset.
  EXPECT_EQ(cost.counts.neuron_updates_active, 800u * cost.counts.steps);
  EXPECT_NEAR(cost.dynamic_j.neuron_updates_active, 800.0 * 25000 * 81e-12, 1e-12);
  // The busiest core is the inhibitory one: 400 updates of 8.4 ns per step at least.
  EXPECT_GE(cost.compute_time_s, 25000 * 400 * 8.4e-9 * (1 - 1e-9));
  EXPECT_GE(cost.counts.synaptic_ops, cost.counts.input_spikes * 400);
}

// An ensemble of 108 experts (2700 places of 25): the placement reported in docs/hardware.md.
TEST(Compile, EnsembleOf108ExpertsOnChips) {
  const auto nets = experts(1);
  const CurrentForm current = map_to_current(nets[0].spec, builtin_profile("loihi1"));
  std::vector<NetworkGraph> graphs;
  for (std::size_t e = 0; e < 108; ++e) {
    graphs.push_back(expert_graph(current.spec, nets[0].name, 8));
    graphs.back().name = "expert" + std::to_string(e);
  }
  const auto spanning = [](const Allocation& a) {
    std::size_t n = 0;
    for (const auto& p : a.partitions) n += p.chips.size() > 1 ? 1 : 0;
    return n;
  };
  for (PlacementStrategy strategy : {PlacementStrategy::Greedy, PlacementStrategy::TrafficAware}) {
    const Allocation one = allocate(graphs, builtin_profile("loihi1"), {.placement = strategy});
    EXPECT_EQ(one.cores.size(), 864u);
    EXPECT_EQ(one.chips, 7);
    EXPECT_EQ(spanning(one), 0u);  // 16 experts of 8 cores fill a chip exactly
  }
  const Allocation greedy = allocate(graphs, builtin_profile("loihi2"), {.placement = PlacementStrategy::Greedy});
  const Allocation aware = allocate(graphs, builtin_profile("loihi2"), {.placement = PlacementStrategy::TrafficAware});
  EXPECT_EQ(greedy.cores.size(), 540u);
  EXPECT_EQ(greedy.chips, 5);
  EXPECT_EQ(aware.chips, 5);
  EXPECT_EQ(spanning(greedy), 4u);  // 128 slots per chip, 5 cores per expert
  EXPECT_EQ(spanning(aware), 0u);
}
