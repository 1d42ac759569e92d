// The integer conductance program in a real partition, against integer sequences worked out by
// hand from the equations of docs/hardware.md section 1b (the Python lines that reproduce them are
// in the comments), and the whole expert against the engine's float conductance models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/hw/conductance_quantiser.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/fixed_conductance_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/hw/presentation.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"
#include "neuroshard/models/spike_list_source.hpp"

#include "../support/hw_expert_shape.hpp"
#include "../support/hw_forms.hpp"

using namespace neuroshard;
using neuroshard::hw::FixedConductanceCompartment;
using Spike = models::SpikeListSource::Spike;

namespace {

// One source and one conductance compartment at dt = 1 ms; records v, g_e, g_i after every step.
struct OneConductanceNeuron {
  Partition partition{{.dt_ms = 1.0}};
  Population<models::SpikeListSource>* source;
  Population<FixedConductanceCompartment>* neuron;
  StateTraceMonitor *v, *ge, *gi;
  SpikeRasterMonitor* spikes;

  OneConductanceNeuron(std::vector<Spike> input, const FixedConductanceCompartment::Parameters& p) {
    source = &partition.add_population<models::SpikeListSource>("input", 1, {std::move(input)});
    neuron = &partition.add_population<FixedConductanceCompartment>("cx", 1, p);
    v = &partition.monitor_state(*neuron, "v", {0});
    ge = &partition.monitor_state(*neuron, "ge", {0});
    gi = &partition.monitor_state(*neuron, "gi", {0});
    spikes = &partition.monitor_spikes(*neuron);
  }
  static std::vector<std::int64_t> trace(const StateTraceMonitor& m) {
    std::vector<std::int64_t> out;
    for (std::size_t s = 0; s < m.steps_recorded(); ++s) out.push_back(static_cast<std::int64_t>(m.at(s, 0)));
    return out;
  }
  std::vector<Step> spike_steps() const {
    std::vector<Step> out;
    for (const auto& e : spikes->events()) out.push_back(e.step);
    return out;
  }
};

// E_rest = 0, E_exc = +10000, E_inh = -10000 units; dt/tau_m = 1/16; 2^12 g units per leak
// conductance; never fires.
FixedConductanceCompartment::Parameters simple() {
  FixedConductanceCompartment::Parameters p;
  p.e_rest = 0;
  p.e_exc = 10000;
  p.e_inh = -10000;
  p.conductance_shift = 12;
  p.membrane_multiplier = 1;
  p.membrane_shift = 4;
  return p;
}

}  // namespace

TEST(FixedConductance, LeakTruncatesTowardZero) {
  // v = 1000 -> v + tz(-v / 16): 1000 - 62 (not 63: -62.5 truncates toward zero) = 938, 880, 825, 774.
  auto p = simple();
  p.v_init = 1000;
  OneConductanceNeuron n({}, p);
  n.partition.run_steps(4);
  EXPECT_EQ(OneConductanceNeuron::trace(*n.v), (std::vector<std::int64_t>{938, 880, 825, 774}));
}

TEST(FixedConductance, SubstepsRunTheEulerStepSeveralTimes) {
  auto p = simple();
  p.v_init = 1000;
  p.substeps = 2;
  OneConductanceNeuron n({}, p);
  n.partition.run_steps(2);
  EXPECT_EQ(OneConductanceNeuron::trace(*n.v), (std::vector<std::int64_t>{880, 774}));
}

TEST(FixedConductance, ExcitatoryConductanceDrivesTowardItsReversal) {
  // A spike at step 0 of weight 64 << 6 = 4096 g units (one leak conductance) reaches g_e at
  // step 1 (one-step delivery); g_e halves every step (dge = 2048). Step 1:
  // J = (0 - 0) + tz(4096 (10000 - 0) / 2^12) = 10000, v = 0 + tz(10000 / 16) = 625; step 2:
  // J = -625 + tz(2048 * 9375 / 4096) = -625 + 4687 = 4062, v = 625 + 253 = 878; ...
  auto p = simple();
  p.dge = 2048;
  OneConductanceNeuron n({{0.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "ge", hw::FixedOneToOne{64, 0, 0});
  n.partition.run_steps(5);
  EXPECT_EQ(OneConductanceNeuron::trace(*n.v), (std::vector<std::int64_t>{0, 625, 878, 965, 975}));
  EXPECT_EQ(OneConductanceNeuron::trace(*n.ge), (std::vector<std::int64_t>{0, 2048, 1024, 512, 256}));
}

TEST(FixedConductance, InhibitoryDriveTruncatesTowardZero) {
  // g_i = 4096 at step 1, keeps 3/4 per step (dgi = 1024). Step 2: drive 3072 (-10000 + 625) / 4096
  // = -7031.25 -> -7031, J = 625 - 7031 = -6406, dv = -400.375 -> -400 (floor would give -401).
  auto p = simple();
  p.dgi = 1024;
  OneConductanceNeuron n({{0.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "gi", hw::FixedOneToOne{64, 0, 0});
  n.partition.run_steps(5);
  EXPECT_EQ(OneConductanceNeuron::trace(*n.v), (std::vector<std::int64_t>{0, -625, -1025, -1276, -1426}));
  EXPECT_EQ(OneConductanceNeuron::trace(*n.gi), (std::vector<std::int64_t>{0, 3072, 2304, 1728, 1296}));
}

TEST(FixedConductance, ConductanceSaturatesAt24Bits) {
  // 255 << (6 + 7) = 2,088,960 per synapse, three per spike: 6,266,880 at step 1, then
  // 6,266,880 more at step 2 (no decay): 12,533,760 saturates at 2^23 - 1.
  auto p = simple();
  OneConductanceNeuron n({{0.0, 0}, {1.0, 0}}, p);
  for (int k = 0; k < 3; ++k) n.partition.connect(*n.source, *n.neuron, "ge", hw::FixedOneToOne{255, 7, 0});
  n.partition.run_steps(3);
  EXPECT_EQ(OneConductanceNeuron::trace(*n.ge), (std::vector<std::int64_t>{0, 6266880, hw::fixed::kStateMax}));
}

TEST(FixedConductance, DendriticSumWrapsAtTheAccumulatorWidth) {
  // Five synapses of 2,088,960 in one step: 10,444,800 wraps in 24 bits to 10,444,800 - 2^24.
  auto p = simple();
  OneConductanceNeuron n({{0.0, 0}}, p);
  for (int k = 0; k < 5; ++k) n.partition.connect(*n.source, *n.neuron, "ge", hw::FixedOneToOne{255, 7, 0});
  n.partition.run_steps(2);
  EXPECT_EQ(OneConductanceNeuron::trace(*n.ge)[1], 10444800 - (1 << 24));
}

TEST(FixedConductance, ThresholdResetRefractoryAndHoldOff) {
  // A constant drive: E_rest far above the threshold. v rises by tz((20000 - v) / 16) per step;
  // the spike needs v > 3000 and more than 6 steps since the last spike (and since the start,
  // as the reference's timer); after it v = -500 and is held for refractory_steps - 1 = 2 steps.
  auto p = simple();
  p.e_rest = 20000;
  p.thresholds = {3000};
  p.v_reset = -500;
  p.refractory_steps = 3;
  p.holdoff_steps = 6;
  OneConductanceNeuron n({}, p);
  n.partition.run_steps(20);
  const auto v = OneConductanceNeuron::trace(*n.v);
  // 1250, 2421, 3519, ... crosses 3000 at step 2 but the hold-off lets it fire only at step 6.
  EXPECT_EQ(std::vector<std::int64_t>(v.begin(), v.begin() + 3), (std::vector<std::int64_t>{1250, 2421, 3519}));
  const auto spikes = n.spike_steps();
  ASSERT_GE(spikes.size(), 2u);
  EXPECT_EQ(spikes[0], 6);
  EXPECT_EQ(spikes[1], 13);  // 7 steps later: the hold-off, not the threshold, sets the interval
  EXPECT_EQ(v[7], -500);     // held
  EXPECT_EQ(v[8], -500);
  EXPECT_EQ(v[9], -500 + (20000 + 500) / 16);  // integrating again: -500 + 1281
}

TEST(FixedConductance, IntegerSynapsesNeedAConductancePort) {
  OneConductanceNeuron n({}, simple());
  try {
    n.partition.connect(*n.source, *n.neuron, "a_in", hw::FixedOneToOne{1, 0, 0});
    FAIL() << "expected an error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("has no port 'a_in'"), std::string::npos) << e.what();
  }
}

TEST(FixedConductance, BadParametersNameTheField) {
  auto p = simple();
  p.substeps = 0;
  EXPECT_THROW(
      {
        try {
          OneConductanceNeuron n({}, p);
        } catch (const ParameterError& e) {
          EXPECT_NE(std::string(e.what()).find("substeps must be in 1 .. 64, got 0"), std::string::npos) << e.what();
          throw;
        }
      },
      ParameterError);
}

// One reference excitatory neuron (E_rest -65, E_exc 0, E_inh -100 mV, tau_m 100 ms, threshold
// -52 mV, 5 ms refractory, 50 ms timer) at dt = 0.1 ms, driven by random excitatory (w = 0.5) and
// inhibitory (w = 2) spikes: the engine's float LifCondAdaptive against the integer program with
// the quantiser's constants (2^16 units per mV, 2^13 per leak conductance, dt/tau_m =
// 33554 / 2^25, dge = 410, dgi = 819; both weights exact in 8 bits). They differ by the 12-bit
// decays (0.1 % and 0.02 % off the Euler factors), the truncations and float32 rounding.
TEST(FixedConductance, SingleNeuronTracksTheFloatModel) {
  constexpr double kScale = 65536.0;
  std::vector<Spike> excitatory, inhibitory;
  RandomStream rng(11, {3});
  constexpr Step kSteps = 40000;  // 4 s
  for (Step t = 0; t < kSteps; ++t) {
    if (rng.uniform() < 0.15) excitatory.push_back({double(t) * 0.1, 0});
    if (rng.uniform() < 0.01) inhibitory.push_back({double(t) * 0.1, 0});
  }
  const auto run = [&](bool fixed) {
    Partition partition({.dt_ms = 0.1});
    auto& exc_in = partition.add_population<models::SpikeListSource>("exc_in", 1, {excitatory});
    auto& inh_in = partition.add_population<models::SpikeListSource>("inh_in", 1, {inhibitory});
    PopulationBase* neuron = nullptr;
    double units_per_mv = 1.0;
    if (fixed) {
      FixedConductanceCompartment::Parameters p;
      p.e_rest = -65 * 65536;
      p.e_exc = 0;
      p.e_inh = -100 * 65536;
      p.v_reset = p.v_init = -65 * 65536;
      p.thresholds = {-52 * 65536};
      p.dge = 410;
      p.dgi = 819;
      p.conductance_shift = 13;
      p.membrane_multiplier = 33554;
      p.membrane_shift = 25;
      p.refractory_steps = 50;
      p.holdoff_steps = 500;
      auto& n = partition.add_population<FixedConductanceCompartment>("n", 1, p);
      partition.connect(exc_in, n, "ge", hw::FixedOneToOne{64, 0, 0});   // 64 << 6 = 0.5 * 2^13
      partition.connect(inh_in, n, "gi", hw::FixedOneToOne{128, 1, 0});  // 128 << 7 = 2 * 2^13
      neuron = &n;
      units_per_mv = kScale;
    } else {
      models::LifCondAdaptive::Parameters p;
      p.v_init_mv = -65;
      auto& n = partition.add_population<models::LifCondAdaptive>("n", 1, p);
      n.state().set_theta(0, 20.0);  // threshold -52 mV
      partition.connect(exc_in, n, "ge", models::OneToOne{0.5f});
      partition.connect(inh_in, n, "gi", models::OneToOne{2.0f});
      neuron = &n;
    }
    auto& v = partition.monitor_state(*neuron, "v", {0});
    auto& spikes = partition.monitor_spikes(*neuron);
    partition.run_steps(kSteps);
    std::pair<std::vector<double>, std::vector<Step>> out;
    for (std::size_t s = 0; s < v.steps_recorded(); ++s) out.first.push_back(v.at(s, 0) / units_per_mv);
    for (const auto& e : spikes.events()) out.second.push_back(e.step);
    return out;
  };
  const auto reference = run(false), fixed = run(true);
  const auto& [v_float, spikes_float] = reference;
  const auto& [v_fixed, spikes_fixed] = fixed;
  ASSERT_GT(spikes_float.size(), 20u);
  ASSERT_EQ(spikes_fixed.size(), spikes_float.size());
  // A spike one step apart shifts every later one (each interval starts at the spike): compare
  // the intervals, and the voltages up to the first spike that differs.
  Step worst_interval = 0;
  for (std::size_t k = 1; k < spikes_float.size(); ++k)
    worst_interval = std::max(worst_interval, std::abs((spikes_fixed[k] - spikes_fixed[k - 1]) -
                                                       (spikes_float[k] - spikes_float[k - 1])));
  std::size_t same = 0;
  while (same < spikes_float.size() && spikes_fixed[same] == spikes_float[same]) ++same;
  const auto until = same < spikes_float.size() ? std::size_t(std::min(spikes_fixed[same], spikes_float[same])) : v_float.size();
  double max_error = 0;
  for (std::size_t s = 0; s < until; ++s) max_error = std::max(max_error, std::abs(v_fixed[s] - v_float[s]));
  std::printf("%zu spikes, the first %zu at the same steps; intervals within %lld steps; max |v_fixed - v_float| "
              "before the first spike that differs (%zu steps): %.5f mV\n",
              spikes_float.size(), same, static_cast<long long>(worst_interval), until, max_error);
  // Measured: 77 spikes, intervals within 6 steps (0.6 ms of ~50 ms), 0.026 mV over 153 ms:
  // the 12-bit decay keeps g_e 0.1 % shorter-lived and truncation takes < 1 unit per step.
  EXPECT_LE(worst_interval, 10);
  EXPECT_LT(max_error, 0.05);
}

// A small expert (36 inputs, 12 excitatory, 12 inhibitory) with weights that 8 bits hold
// exactly, at the reference step (delays under 6.2 ms fit 62 steps of 0.1 ms, so no substeps):
// the integer program and the engine's float conductance models see the same input spikes and
// differ by the 12-bit conductance decays and the truncations only.
TEST(FixedConductance, ExpertAgreesWithTheFloatConductanceModel) {
  std::vector<std::vector<float>> prototypes(3, std::vector<float>(36));
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 36; ++i) prototypes[k][i] = float((i * 7 + k * 11) % 36) / 35.f;
  hw::SyntheticExpertOptions o;
  o.excitatory = 12;
  o.weight_sum = 16.0;
  o.max_delay_ms = 5.0;
  hw::ExpertNetwork e = hw::synthetic_expert(test_support::hw_expert_shape(), prototypes, o);
  for (float& w : e.input_weights.reshaped()) w = std::round(w * 128.f) / 128.f;  // exact in 8 bits
  e.excitatory_to_inhibitory = 10.375f;                                            // 166 << 9 / 2^13
  const hw::ResourceProfile profile = hw::builtin_profile("loihi2");
  hw::MappingOptions mapping;
  mapping.hw_dt_ms = 0.1;
  const NetworkSpec reference = test_support::hw_expert_spec(e);
  hw::ExpertForms forms{"expert", reference, hw::map_to_current(reference, profile, mapping), {}, {}};
  forms.fixed_conductance = hw::quantise_conductance(reference, forms.current.spec, profile);
  ASSERT_EQ(test_support::fixed_parts(*forms.fixed_conductance).excitatory.substeps, 1);
  for (const auto& g : forms.fixed_conductance->report.groups) EXPECT_EQ(g.relative_rms_error, 0.0) << g.name;

  const std::vector<std::vector<float>> rates(4, std::vector<float>(36, 120.f));
  const hw::PresentationSchedule schedule{100, 350, 150};
  const auto spikes = hw::poisson_presentations(rates, schedule, e.dt_ms, 5);
  const auto conductance = hw::run_presentations(forms.spec(hw::Backend::FloatConductance), spikes, rates.size(), schedule);
  const auto fixed = hw::run_presentations(forms.spec(hw::Backend::FixedConductance), spikes, rates.size(), schedule);
  std::uint32_t total = 0, difference = 0;
  for (std::size_t k = 0; k < rates.size(); ++k)
    for (std::size_t n = 0; n < 12; ++n) {
      total += conductance.excitatory_counts[k][n];
      difference += std::uint32_t(std::abs(int(conductance.excitatory_counts[k][n]) - int(fixed.excitatory_counts[k][n])));
    }
  std::printf("float conductance %u spikes, fixed conductance differs by %u in per-neuron counts\n", total, difference);
  EXPECT_GT(total, 40u);
  EXPECT_LE(difference, total / 10);  // measured: 12 of 188
}

