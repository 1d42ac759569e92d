// The integer compartment and synapses in a real partition, step by step, against integer
// sequences worked out by hand.
#include <gtest/gtest.h>

#include <vector>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/spike_list_source.hpp"

using namespace neuroshard;
using neuroshard::hw::FixedCompartment;
using Spike = models::SpikeListSource::Spike;

namespace {

// One source, one fixed compartment: records u, v after every step and the spike steps.
struct OneNeuron {
  Partition partition{{.dt_ms = 1.0}};
  Population<models::SpikeListSource>* source;
  Population<FixedCompartment>* neuron;
  StateTraceMonitor* u;
  StateTraceMonitor* v;
  SpikeRasterMonitor* spikes;

  OneNeuron(std::vector<Spike> input, const FixedCompartment::Parameters& p) {
    source = &partition.add_population<models::SpikeListSource>("input", 1, {std::move(input)});
    neuron = &partition.add_population<FixedCompartment>("cx", 1, p);
    u = &partition.monitor_state(*neuron, "u", {0});
    v = &partition.monitor_state(*neuron, "v", {0});
    spikes = &partition.monitor_spikes(*neuron);
  }
  std::vector<std::int64_t> trace(const StateTraceMonitor& m) const {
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

FixedCompartment::Parameters silent() {
  FixedCompartment::Parameters p;
  p.threshold_mantissas = {hw::fixed::kThresholdMantissaMax};
  return p;
}

}  // namespace

TEST(FixedCompartment, CurrentDecayAndOneStepSynapticDelay) {
  auto p = silent();
  p.du = 1023;  // u's field is offset by one: keeps (4096 - 1024) / 4096 = 3/4 per step
  OneNeuron n({{0.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "a_in", hw::FixedOneToOne{100, 0, 0});  // 100 << 6 = 6400
  n.partition.run_steps(7);
  // The spike of step 0 reaches u at step 1; then u = trunc(u * 3072 / 4096), v integrates u (dv = 0).
  EXPECT_EQ(n.trace(*n.u), (std::vector<std::int64_t>{0, 6400, 4800, 3600, 2700, 2025, 1518}));
  EXPECT_EQ(n.trace(*n.v), (std::vector<std::int64_t>{0, 6400, 11200, 14800, 17500, 19525, 21043}));
}

TEST(FixedCompartment, NegativeValuesDecayTowardZero) {
  auto p = silent();
  p.du = 1023;
  p.dv = 2048;  // v's field has no offset: keeps 1/2 per step
  OneNeuron n({{0.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "a_in", hw::FixedOneToOne{-100, 0, 0});
  n.partition.run_steps(7);
  EXPECT_EQ(n.trace(*n.u), (std::vector<std::int64_t>{0, -6400, -4800, -3600, -2700, -2025, -1518}));
  // v = trunc(v / 2) + u: -6400; -3200 - 4800 = -8000; -4000 - 3600 = -7600; -3800 - 2700 = -6500;
  // -3250 - 2025 = -5275; -2637 (toward zero, not -2638) - 1518 = -4155.
  EXPECT_EQ(n.trace(*n.v), (std::vector<std::int64_t>{0, -6400, -8000, -7600, -6500, -5275, -4155}));
}

TEST(FixedCompartment, AxonDelayAddsWholeSteps) {
  auto p = silent();
  OneNeuron n({{0.0, 0}}, p);
  hw::FixedDense dense{hw::IntMatrix::Constant(1, 1, 100), hw::IntMatrix::Constant(1, 1, 3), 0, 0};
  n.partition.connect(*n.source, *n.neuron, "a_in", dense);
  n.partition.run_steps(6);
  // Delay 3 on top of the one-step delivery: the spike of step 0 enters u at step 4; du = 0 still
  // loses 1/4096 a step: 6400 * 4095 / 4096 = 6398.4 -> 6398.
  EXPECT_EQ(n.trace(*n.u), (std::vector<std::int64_t>{0, 0, 0, 0, 6400, 6398}));
}

TEST(FixedCompartment, CurrentWrapsAt24Bits) {
  auto p = silent();
  p.u_init = (1 << 23) - 100;
  OneNeuron n({{0.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "a_in", hw::FixedOneToOne{100, 0, 0});
  n.partition.run_steps(2);
  // du = 0 keeps 4095/4096: 8388508 -> 8386460; then 8384412 + 6400 = 8390812 = 2^23 + 2204 -> -2^23 + 2204.
  EXPECT_EQ(n.trace(*n.u), (std::vector<std::int64_t>{8386460, -(1 << 23) + 2204}));
}

TEST(FixedCompartment, VoltageSaturatesAndStillFires) {
  auto p = silent();
  p.u_init = -5'000'000;
  OneNeuron low({}, p);
  low.partition.run_steps(3);
  // u = -5000000 * 4095 / 4096 = -4998779.3 -> -4998779 at step 0; v saturates from step 1.
  EXPECT_EQ(low.trace(*low.v), (std::vector<std::int64_t>{-4'998'779, -8388607, -8388607}));

  p.u_init = 5'000'000;  // v saturates at 2^23 - 1, above the largest threshold 8388544
  OneNeuron high({}, p);
  high.partition.run_steps(3);
  EXPECT_EQ(high.spike_steps(), (std::vector<Step>{1}));
}

TEST(FixedCompartment, ThresholdIsStrictAndRefractoryHoldsV) {
  auto p = silent();
  p.bias_mantissas = {64};       // v grows by 64 per step
  p.threshold_mantissas = {3};   // threshold 192
  OneNeuron free({}, p);
  free.partition.run_steps(12);
  // v = 64, 128, 192 (equal: no spike), 256 (spike, reset to 0), then the same again.
  EXPECT_EQ(free.spike_steps(), (std::vector<Step>{3, 7, 11}));
  EXPECT_EQ(free.trace(*free.v), (std::vector<std::int64_t>{64, 128, 192, 0, 64, 128, 192, 0, 64, 128, 192, 0}));

  p.refractory_steps = 2;  // v held at 0 for two more steps after each spike
  OneNeuron held({}, p);
  held.partition.run_steps(16);
  EXPECT_EQ(held.spike_steps(), (std::vector<Step>{3, 9, 15}));
  EXPECT_EQ(held.trace(*held.v),
            (std::vector<std::int64_t>{64, 128, 192, 0, 0, 0, 64, 128, 192, 0, 0, 0, 64, 128, 192, 0}));
}

TEST(FixedCompartment, HoldOffLetsVIntegrateButBlocksSpikes) {
  auto p = silent();
  p.bias_mantissas = {64};
  p.threshold_mantissas = {1};  // threshold 64
  p.holdoff_steps = 5;          // a spike needs more than 5 steps since the last
  OneNeuron n({}, p);
  n.partition.run_steps(14);
  EXPECT_EQ(n.spike_steps(), (std::vector<Step>{1, 7, 13}));
  // After the spike at 1, v climbs past the threshold (128 at step 3) and fires only at step 7.
  EXPECT_EQ(n.trace(*n.v)[6], 320);
}

TEST(FixedCompartment, BiasExponentAndFloor) {
  auto p = silent();
  p.bias_mantissas = {-4};
  p.bias_exponents = {4};  // -64 per step
  p.v_min = -200;
  OneNeuron n({}, p);
  n.partition.run_steps(5);
  EXPECT_EQ(n.trace(*n.v), (std::vector<std::int64_t>{-64, -128, -192, -200, -200}));
}

TEST(FixedCompartment, AccumulatorWrapsAtItsWidth) {
  auto p = silent();
  p.accumulator_bits = 8;
  OneNeuron n({{0.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "a_in", hw::FixedOneToOne{3, 0, 0});  // 3 << 6 = 192, wraps to -64
  n.partition.run_steps(2);
  EXPECT_EQ(n.trace(*n.u), (std::vector<std::int64_t>{0, -64}));
}

TEST(FixedCompartment, FloatProjectionsAreTruncatedTowardZero) {
  auto p = silent();
  OneNeuron n({{0.0, 0}, {1.0, 0}}, p);
  n.partition.connect(*n.source, *n.neuron, "a_in", models::OneToOne{-2.7f});
  n.partition.run_steps(3);
  // -2.7 -> -2; then -2 * 4095 / 4096 = -1.9995 -> -1 (du = 0 still decays u), -1 - 2 = -3.
  EXPECT_EQ(n.trace(*n.u), (std::vector<std::int64_t>{0, -2, -3}));
}

TEST(FixedCompartment, AllButSelfAndOneToOneTargets) {
  Partition partition({.dt_ms = 1.0});
  auto& src = partition.add_population<models::SpikeListSource>("input", 3, {{{0.0, 0}, {0.0, 1}}});
  auto& cx = partition.add_population<FixedCompartment>("cx", 3, silent());
  partition.connect(src, cx, "a_in", hw::FixedAllToAllButSelf{-5, -1, 0});
  partition.connect(src, cx, "a_in", hw::FixedOneToOne{9, -2, 0});
  auto& u = partition.monitor_state(cx, "u", {0, 1, 2});
  partition.run_steps(2);
  // A negative exponent floors each step's sum of mantissas, not each weight. Sources 0 and 1 fire:
  // targets 0 and 1 get one -5 (-5 >> 1 = -3, x 64 = -192) and their own 9 (9 >> 2 = 2: 128);
  // target 2 gets both -5s (-10 >> 1 = -5: -320; per weight it would be -384) and no 9.
  EXPECT_EQ(u.at(1, 0), -64);
  EXPECT_EQ(u.at(1, 1), -64);
  EXPECT_EQ(u.at(1, 2), -320);
  EXPECT_EQ(partition.synaptic_events(), 6u);
}

TEST(FixedCompartment, DenseSumsMantissasBeforeTheExponent) {
  Partition partition({.dt_ms = 1.0});
  auto& src = partition.add_population<models::SpikeListSource>("input", 3, {{{0.0, 0}, {0.0, 1}, {0.0, 2}}});
  auto& cx = partition.add_population<FixedCompartment>("cx", 2, silent());
  hw::IntMatrix w(3, 2);
  w << 1, 3,
       1, 3,
       1, 0;
  partition.connect(src, cx, "a_in", hw::FixedDense{w, {}, -1, 0});
  auto& u = partition.monitor_state(cx, "u", {0, 1});
  partition.run_steps(2);
  // Target 0: 1 + 1 + 1 = 3 >> 1 = 1 -> 64 (per weight: 0). Target 1: 3 + 3 = 6 >> 1 = 3 -> 192 (per weight: 128).
  EXPECT_EQ(u.at(1, 0), 64);
  EXPECT_EQ(u.at(1, 1), 192);
}

TEST(FixedCompartment, PerNeuronBiasAndPeriodicReset) {
  Partition partition({.dt_ms = 1.0});
  auto p = silent();
  p.bias_mantissas = {3, -1};
  p.bias_exponents = {2, 7};  // 12 and -128 per step
  p.reset_interval = 4;
  p.reset_phase = 2;          // u and v cleared at the start of steps 2, 6, ...
  auto& cx = partition.add_population<FixedCompartment>("cx", 2, p);
  auto& v = partition.monitor_state(cx, "v", {0, 1});
  partition.run_steps(7);
  const std::vector<double> v0{12, 24, 12, 24, 36, 48, 12}, v1{-128, -256, -128, -256, -384, -512, -128};
  for (std::size_t t = 0; t < v0.size(); ++t) {
    EXPECT_EQ(v.at(t, 0), v0[t]) << "step " << t;
    EXPECT_EQ(v.at(t, 1), v1[t]) << "step " << t;
  }
}

TEST(FixedCompartment, RejectsFieldsOutsideTheirWidths) {
  Partition partition;
  auto p = silent();
  p.du = 4096;
  EXPECT_THROW(partition.add_population<FixedCompartment>("a", 1, p), ParameterError);
  p = silent();
  p.threshold_mantissas = {1 << 17};
  EXPECT_THROW(partition.add_population<FixedCompartment>("b", 1, p), ParameterError);
  p = silent();
  p.bias_mantissas = {4096};
  EXPECT_THROW(partition.add_population<FixedCompartment>("c", 1, p), ParameterError);
  p = silent();
  p.threshold_mantissas = {1, 2};
  EXPECT_THROW(partition.add_population<FixedCompartment>("d", 3, p), ParameterError);
  p = silent();
  p.bias_exponents = {0, 1};
  EXPECT_THROW(partition.add_population<FixedCompartment>("e", 3, p), ParameterError);
  p = silent();
  p.reset_interval = 4;
  p.reset_phase = 4;
  EXPECT_THROW(partition.add_population<FixedCompartment>("f", 1, p), ParameterError);
}

TEST(FixedSynapses, NeedAFixedCompartmentAndValidFields) {
  Partition partition({.dt_ms = 1.0});
  auto& src = partition.add_population<models::SpikeListSource>("input", 1, {});
  auto& other = partition.add_population<models::SpikeListSource>("other", 1, {});
  auto& cx = partition.add_population<FixedCompartment>("cx", 1, silent());
  try {
    partition.connect(src, other, "a_in", hw::FixedOneToOne{1, 0, 0});
    FAIL() << "expected an error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("compartment_fixed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(partition.connect(src, cx, "a_in", hw::FixedOneToOne{256, 0, 0}), ParameterError);
  EXPECT_THROW(partition.connect(src, cx, "a_in", hw::FixedOneToOne{-256, 0, 0}), ParameterError);  // one sign: -255
  // A mixed-sign group of 8 bits spends the lowest bit on the sign: odd mantissas cannot be stored.
  hw::IntMatrix mixed(1, 1);
  mixed << 5;
  EXPECT_NO_THROW(partition.connect(src, cx, "a_in", hw::FixedDense{mixed}));
  try {
    auto& two = partition.add_population<FixedCompartment>("cx2", 2, silent());
    hw::IntMatrix odd(1, 2);
    odd << 5, -4;
    partition.connect(src, two, "a_in", hw::FixedDense{odd});
    FAIL() << "expected an error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("mantissa 5 (source 0, target 0) cannot be stored in a mixed-sign group of 8 "
                                         "weight bits (it would be stored as 4"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(partition.connect(src, cx, "a_in", hw::FixedOneToOne{1, 8, 0}), ParameterError);
  EXPECT_THROW(partition.connect(src, cx, "a_in", hw::FixedDense{hw::IntMatrix::Constant(2, 1, 1)}), ParameterError);
}
