// One neuron, float model and integer model with exactly representable parameters: they differ
// only by the truncation of the two decays. Truncation moves u by less than one unit per step,
// so |u_fixed - u_float| < 1 / du' where du' = du / 4096 is the fraction u loses per step, and
// |v_fixed - v_float| < (1 / du' + 1) / dv' units: the bound asserted here (plus float32
// rounding of the float model, 1e-4 mV), and spike trains equal within one step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/hw/float_compartment.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/spike_list_source.hpp"

using namespace neuroshard;
using Spike = models::SpikeListSource::Spike;

namespace {

constexpr double kScale = 65536.0;  // units per mV: thresholds and weights below are exact in it
constexpr std::int32_t kDu = 1024, kDv = 64;

struct Trajectory {
  std::vector<double> v;  // mV
  std::vector<Step> spikes;
};

// Two sources: excitatory +1.5 mV/step, inhibitory -0.75 mV/step.
std::vector<Spike> random_input(std::uint64_t seed, Step steps) {
  RandomStream rng(seed, {7});
  std::vector<Spike> spikes;
  for (Step t = 0; t < steps; ++t) {
    if (rng.uniform() < 0.12) spikes.push_back({double(t), 0});
    if (rng.uniform() < 0.05) spikes.push_back({double(t), 1});
  }
  return spikes;
}

template <class Build>
Trajectory run(const std::vector<Spike>& input, Step steps, Build&& build, double units_per_mv) {
  Partition partition({.dt_ms = 1.0});
  auto& source = partition.add_population<models::SpikeListSource>("input", 2, {input});
  PopulationBase& neuron = build(partition, source);
  auto& v = partition.monitor_state(neuron, "v", {0});
  auto& spikes = partition.monitor_spikes(neuron);
  partition.run_steps(steps);
  Trajectory r;
  for (std::size_t s = 0; s < v.steps_recorded(); ++s) r.v.push_back(v.at(s, 0) / units_per_mv);
  for (const auto& e : spikes.events()) r.spikes.push_back(e.step);
  return r;
}

Trajectory run_float(const std::vector<Spike>& input, Step steps) {
  return run(input, steps, [](Partition& p, PopulationBase& source) -> PopulationBase& {
    hw::FloatCompartment::Parameters c;
    c.du = kDu / 4096.0;
    c.dv = kDv / 4096.0;
    c.thresholds = {20.0};
    c.refractory_steps = 3;
    auto& neuron = p.add_population<hw::FloatCompartment>("cx", 1, c);
    Eigen::MatrixXf w(2, 1);
    w << 1.5f, -0.75f;
    p.connect(source, neuron, "a_in", models::Dense{w});
    return neuron;
  }, 1.0);
}

Trajectory run_fixed(const std::vector<Spike>& input, Step steps) {
  return run(input, steps, [](Partition& p, PopulationBase& source) -> PopulationBase& {
    hw::FixedCompartment::Parameters c;
    c.du = kDu - hw::fixed::kCurrentDecayOffset;  // the field that stands for a loss of kDu / 4096
    c.dv = kDv;
    c.threshold_mantissas = {std::int32_t(20 * kScale / 64)};  // 20 mV
    c.refractory_steps = 3;
    auto& neuron = p.add_population<hw::FixedCompartment>("cx", 1, c);
    hw::IntMatrix m(2, 1);
    m << 192, -96;  // x 2^(6+3): 98304 = 1.5 mV, -49152 = -0.75 mV
    p.connect(source, neuron, "a_in", hw::FixedDense{m, {}, 3, 0});
    return neuron;
  }, kScale);
}

}  // namespace

TEST(FloatFixedAgreement, SingleNeuronWithinTheTruncationBound) {
  const double bound_units = (4096.0 / kDu + 1.0) / (kDv / 4096.0);  // (4 + 1) * 64 = 320
  const double bound_mv = bound_units / kScale + 1e-4;
  const Step steps = 20000;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto input = random_input(seed, steps);
    const Trajectory f = run_float(input, steps), x = run_fixed(input, steps);
    ASSERT_GT(f.spikes.size(), 50u) << "the test input must make the neuron fire";
    // While the spike trains agree, the voltages agree within the bound.
    double worst = 0;
    std::size_t compared = 0;
    for (std::size_t t = 0; t < f.v.size(); ++t) {
      const auto fired_before = [t](const std::vector<Step>& s) {
        return std::vector<Step>(s.begin(), std::lower_bound(s.begin(), s.end(), Step(t) + 1));
      };
      if (fired_before(f.spikes) != fired_before(x.spikes)) break;
      worst = std::max(worst, std::abs(f.v[t] - x.v[t]));
      ++compared;
    }
    std::printf("seed %llu: %zu steps with equal spikes, max |v_float - v_fixed| = %.6f mV (bound %.6f), %zu / %zu spikes\n",
                static_cast<unsigned long long>(seed), compared, worst, bound_mv, f.spikes.size(), x.spikes.size());
    EXPECT_GT(compared, 2000u) << "seed " << seed;
    EXPECT_LE(worst, bound_mv) << "seed " << seed;
    EXPECT_GT(worst, 0.0) << "the decays must actually truncate";
    // Over the whole run: the same number of spikes within one, each within one step of the other's.
    EXPECT_LE(std::abs(long(f.spikes.size()) - long(x.spikes.size())), 1) << "seed " << seed;
    std::size_t matched = 0;
    for (Step s : x.spikes)
      for (Step r : f.spikes)
        if (std::abs(r - s) <= 1) {
          ++matched;
          break;
        }
    EXPECT_GE(matched + 1, x.spikes.size()) << "seed " << seed;
  }
}
