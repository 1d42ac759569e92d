// The quantiser and its threshold clustering against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "neuroshard/hw/conductance_quantiser.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/hw/threshold_clustering.hpp"

#include "../support/hw_expert_shape.hpp"
#include "../support/hw_forms.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

// 2 inputs -> 3 excitatory with thresholds 10, 20, 30 mV; weights in mV per step.
test_support::CurrentParts small_current() {
  test_support::CurrentParts c;
  c.name = "hand";
  c.dt_ms = 0.2;
  c.excitatory.du = 0.25;
  c.excitatory.dv = 0.001999;
  c.excitatory.thresholds = {10.0, 20.0, 30.0};
  c.inhibitory.du = 0.25;
  c.inhibitory.dv = 0.0199;
  c.inhibitory.thresholds = {5.0};
  c.input_weights.resize(2, 3);
  c.input_weights << 0.5f, 0.25f, 0.0f, 0.001f, 0.125f, 0.375f;
  c.input_delay_steps = IntMatrix::Zero(2, 3);
  c.excitatory_to_inhibitory = 1.0f;
  c.inhibitory_to_excitatory = -0.5f;
  return c;
}

// The hand-made float-current network quantised, read back into its parts.
test_support::FixedCurrentParts quantised(const test_support::CurrentParts& c, const ResourceProfile& profile,
                                          const QuantiserOptions& options = {}, std::vector<std::int32_t> cores = {}) {
  PopulationCores by_population;
  if (!cores.empty()) by_population["exc"] = std::move(cores);
  return test_support::fixed_parts(quantise(test_support::current_spec(c), profile, options, by_population));
}

ResourceProfile unlimited_thresholds() {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.threshold_configurations = 0;
  return p;
}

}  // namespace

TEST(Quantiser, ScaleDecaysThresholdsAndWeightsByHand) {
  const test_support::FixedCurrentParts f = quantised(small_current(), unlimited_thresholds());
  const auto& pe = f.report.populations[0];
  // The largest threshold (30 mV) takes the largest mantissa: S = 131071 * 64 / 30 units per mV.
  const double S = 131071.0 * 64.0 / 30.0;
  EXPECT_NEAR(pe.scale_per_mv, S, 1e-6);
  EXPECT_EQ(pe.scale_reason, "the largest threshold");
  // 10 mV -> 43690.33 -> 43690, 20 -> 87380.67 -> 87381, 30 -> 131071.
  EXPECT_EQ(f.excitatory.threshold_mantissas, (std::vector<std::int32_t>{43690, 87381, 131071}));
  // du = round(0.25 * 4096) - 1 = 1023 (u's field is offset by one); dv = round(0.001999 * 4096) =
  // round(8.188) = 8, 2.3 % too fast.
  EXPECT_EQ(f.excitatory.du, 1023);
  EXPECT_EQ(pe.du_relative_error, 0.0);
  EXPECT_EQ(f.excitatory.dv, 8);
  EXPECT_NEAR(pe.dv_relative_error, (8 / 4096.0 - 0.001999) / 0.001999, 1e-12);
  // Input weights: 0.5 mV = 139809.07 units needs 2^(6+e) >= 548.3: e = 4, unit 1024 units.
  EXPECT_EQ(f.input.exponent, 4);
  EXPECT_EQ(f.input.mantissas(0, 0), 137);  // 136.53
  EXPECT_EQ(f.input.mantissas(0, 1), 68);   // 68.27
  EXPECT_EQ(f.input.mantissas(0, 2), 0);
  EXPECT_EQ(f.input.mantissas(1, 0), 0);    // 0.27: a non-zero weight lost
  EXPECT_EQ(f.input.mantissas(1, 1), 34);   // 34.13
  EXPECT_EQ(f.input.mantissas(1, 2), 102);  // 102.4
  EXPECT_EQ(f.report.groups[0].zeroed, 1u);
  EXPECT_EQ(f.report.groups[0].sign_mode, "excitatory");
  // Inhibition -0.5 mV = -139809.07 units: e = 4, mantissa -137 (inhibitory sign mode).
  EXPECT_EQ(f.inhibitory_to_excitatory.exponent, 4);
  EXPECT_EQ(f.inhibitory_to_excitatory.mantissa, -137);
  EXPECT_EQ(f.report.groups[2].sign_mode, "inhibitory");
  // Worst-case one-step input of the dense group: column 0, (137 + 0) * 1024.
  EXPECT_EQ(f.report.groups[0].worst_case_step_input, std::max({137 + 0, 68 + 34, 0 + 102}) * 1024);
}

TEST(Quantiser, WeightRoundingModesAndBits) {
  auto c = small_current();
  QuantiserOptions floor{.weight_bits = 8, .rounding = WeightRounding::Floor};
  const test_support::FixedCurrentParts f = quantised(c, unlimited_thresholds(), floor);
  EXPECT_EQ(f.input.mantissas(0, 0), 136);
  EXPECT_EQ(f.input.mantissas(1, 2), 102);
  // Floor moves negative weights away from zero: -136.53 -> -137; toward zero gives -136.
  EXPECT_EQ(f.inhibitory_to_excitatory.mantissa, -137);
  const test_support::FixedCurrentParts t = quantised(c, unlimited_thresholds(), {.weight_bits = 8, .rounding = WeightRounding::TowardZero});
  EXPECT_EQ(t.inhibitory_to_excitatory.mantissa, -136);
  // 4 bits: the 4 low mantissa bits are dropped, values round to multiples of 16.
  const test_support::FixedCurrentParts four = quantised(c, unlimited_thresholds(), {.weight_bits = 4});
  EXPECT_EQ(four.input.exponent, 4);
  EXPECT_EQ(four.input.mantissas(0, 0), 144);  // 136.53 / 16 = 8.53 -> 9 -> 144
  EXPECT_EQ(four.input.mantissas(1, 1), 32);   // 34.13 / 16 = 2.13 -> 2 -> 32
  EXPECT_THROW(quantised(c, unlimited_thresholds(), {.weight_bits = 9}), ParameterError);
}

TEST(Quantiser, WeightsWiderThanTheEightBitMantissasAreRefused) {
  // A profile made in code that allows 12 bits still gets 8-bit mantissas: 9 bits would be billed,
  // not stored.
  ResourceProfile wide = unlimited_thresholds();
  wide.synapses.max_weight_bits = 12;
  try {
    quantised(small_current(), wide, {.weight_bits = 9});
    FAIL() << "expected an error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("weight_bits must be in 1 .. 8 (profile 'loihi1'), got 9"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(quantised(small_current(), wide, {.weight_bits = 8}).input.mantissas(0, 0), 137);
}

TEST(Quantiser, MixedSignsNeedTwoWeightBits) {
  auto c = small_current();
  c.input_weights << 0.5f, -0.25f, 0.0f, 0.001f, 0.125f, 0.375f;
  // One bit is the sign's: no magnitude would be left, every weight would become 0.
  try {
    quantised(c, unlimited_thresholds(), {.weight_bits = 1});
    FAIL() << "expected an error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("weight group 'input -> excitatory' has weights of both signs and needs "
                                         "weight_bits >= 2"), std::string::npos) << e.what();
  }
  // Two bits: a sign and one magnitude bit, steps of 128; 136.53 -> 128, -68.27 -> -128.
  const test_support::FixedCurrentParts two = quantised(c, unlimited_thresholds(), {.weight_bits = 2});
  EXPECT_EQ(two.input.mantissas(0, 0), 128);
  EXPECT_EQ(two.input.mantissas(0, 1), -128);
  // Groups of one sign keep their one magnitude bit.
  EXPECT_EQ(quantised(small_current(), unlimited_thresholds(), {.weight_bits = 1}).input.mantissas(0, 0), 128);
}

TEST(Quantiser, MixedSignLosesOneBitAndTheExponentStopsAtMinusSix) {
  auto c = small_current();
  c.input_weights << 0.5f, -0.25f, 0.0f, 0.001f, 0.125f, 0.375f;
  const test_support::FixedCurrentParts f = quantised(c, unlimited_thresholds());
  EXPECT_EQ(f.report.groups[0].sign_mode, "mixed");
  EXPECT_EQ(f.input.mantissas(0, 0), 136);   // 136.53 / 2 = 68.27 -> 68 -> 136
  EXPECT_EQ(f.input.mantissas(0, 1), -68);

  c = small_current();
  c.input_weights *= 1e-6f;  // tiny weights: the exponent stops at -6, mantissas just get small
  const test_support::FixedCurrentParts tiny = quantised(c, unlimited_thresholds());
  EXPECT_EQ(tiny.input.exponent, -6);
  EXPECT_EQ(tiny.input.mantissas(0, 0), 0);  // 0.14 units
  // A negative exponent floors each step's sum to whole activation units (64 units); the report says how much.
  EXPECT_EQ(f.report.groups[0].step_floor_mv_per_step, 0.0);
  EXPECT_NEAR(tiny.report.groups[0].step_floor_mv_per_step, 64 / tiny.report.populations[0].scale_per_mv, 1e-12);
}

TEST(Quantiser, BiasFloorAndPowerOfTwoFloor) {
  auto c = small_current();
  c.inhibitory.thresholds = {60.0};
  c.inhibitory.bias = -0.2985;
  c.inhibitory.v_min = -40.0;
  c.inhibitory.v_init = -40.0;
  const test_support::FixedCurrentParts f = quantised(c, unlimited_thresholds());
  const auto& pi = f.report.populations[1];
  // The threshold sets the scale (8388544 / 60 < 8388607 / 40 per mV); Loihi 1's floor must be
  // -(2^k - 1), so the scale drops to (2^22 - 1) / 40 and the floor is exactly -40 mV.
  EXPECT_NEAR(pi.scale_per_mv, (std::ldexp(1.0, 22) - 1) / 40.0, 1e-9);
  EXPECT_NE(pi.scale_reason.find("the largest threshold, lowered so that v_min is -(2^22 - 1)"), std::string::npos)
      << pi.scale_reason;
  EXPECT_EQ(f.inhibitory.v_min, -((1 << 22) - 1));
  EXPECT_NEAR(pi.v_min_mv, -40.0, 1e-9);
  EXPECT_EQ(f.inhibitory.v_init, -((1 << 22) - 1));
  EXPECT_EQ(f.inhibitory.threshold_mantissas, (std::vector<std::int32_t>{98304}));  // 98303.98
  // Bias: -0.2985 mV = -31299.99 units: exponent 3, mantissa -3912 (x 8 = -31296).
  EXPECT_EQ(f.inhibitory.bias_exponents, std::vector<int>{3});
  EXPECT_EQ(f.inhibitory.bias_mantissas, std::vector<std::int32_t>{-3912});
  EXPECT_NEAR(pi.bias_error_mv, (-31296 - c.inhibitory.bias * pi.scale_per_mv) / pi.scale_per_mv, 1e-9);

  // Without the power-of-two restriction the floor is rounded in the threshold's scale.
  ResourceProfile p2 = unlimited_thresholds();
  p2.neurons.v_min_power_of_two = false;
  const test_support::FixedCurrentParts g = quantised(c, p2);
  EXPECT_NEAR(g.report.populations[1].scale_per_mv, 8388544 / 60.0, 1e-9);
  EXPECT_EQ(g.inhibitory.v_min, -5592363);  // -5592362.67
}

TEST(Quantiser, ThresholdConfigurationLimitClustersPerCore) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.threshold_configurations = 2;
  const test_support::FixedCurrentParts f = quantised(small_current(), p);
  // Mantissas 43690, 87381, 131071 in 2 levels: {43690} and {87381, 131071} (the closer pair),
  // whose mean is 109226.
  EXPECT_EQ(f.excitatory.threshold_mantissas, (std::vector<std::int32_t>{43690, 109226, 109226}));
  const auto& t = f.report.populations[0].thresholds;
  EXPECT_FALSE(t.representable);
  EXPECT_EQ(t.distinct_float, 3u);
  EXPECT_EQ(t.distinct_fixed, 2u);
  EXPECT_NE(t.fallback.find("2 best levels"), std::string::npos) << t.fallback;
  EXPECT_NEAR(t.max_abs_error_mv, 21845.0 * 64 / f.report.populations[0].scale_per_mv, 1e-3);

  // On separate cores each core's thresholds fit: nothing is lost.
  const std::vector<std::int32_t> cores{0, 0, 1};
  const test_support::FixedCurrentParts split = quantised(small_current(), p, {}, cores);
  EXPECT_EQ(split.excitatory.threshold_mantissas, (std::vector<std::int32_t>{43690, 87381, 131071}));
  EXPECT_TRUE(split.report.populations[0].thresholds.representable);

  // The split policy refuses to cluster.
  EXPECT_THROW(quantised(small_current(), p, {.thresholds = ThresholdPolicy::SplitCores}), ParameterError);
}

TEST(ThresholdClustering, OptimalOneDimensionalLevels) {
  const std::vector<std::int32_t> v{1, 2, 3, 10, 11, 12, 50};
  EXPECT_EQ(cluster_levels(v, 3), (std::vector<std::int32_t>{2, 2, 2, 11, 11, 11, 50}));
  EXPECT_EQ(cluster_levels(v, 7), v);
  EXPECT_EQ(cluster_levels(v, 1), (std::vector<std::int32_t>(7, 13)));  // mean 89 / 7 = 12.7
  // Multiplicities weigh: three 0s and one 9 in one cluster give 2 (2.25 rounded).
  EXPECT_EQ(cluster_levels(std::vector<std::int32_t>{0, 0, 0, 9, 100}, 2), (std::vector<std::int32_t>{2, 2, 2, 2, 100}));
  EXPECT_EQ(distinct_count(v), 7u);
  EXPECT_THROW(cluster_levels(v, 0), ParameterError);
}

// The conductance program's constants for the reference expert, worked out by hand
// (docs/hardware.md section 1b): 2^16 units per mV (v_init = -105 mV: 2^23 / 105 = 79,891 lies
// between 2^16 and 2^17), 2^13 units per leak conductance, dt/tau_m = 0.001 as 33554 / 2^25
// (0.001 x 2^26 = 67,109 would not fit 16 bits) and 0.01 as 41943 / 2^22, dge = round(4096 x 0.1)
// = 410, dgi = round(4096 x 0.2) = 819, exc -> inh 10.4 x 2^13 = 85,196.8 -> 166 << (6 + 3),
// inh -> exc 17 x 2^13 = 139,264 = 136 << (6 + 4) exactly; 0.2 ms hardware step, 2 substeps,
// refractory 25 and 10 steps, hold-off 250 steps; thresholds -72 + theta mV.
TEST(ConductanceQuantiser, ReferenceConstantsByHand) {
  ExpertNetwork e = test_support::hw_expert_shape();
  e.input_weights = Eigen::MatrixXf::Constant(4, 3, 0.25f);
  e.input_weights(0, 0) = 1.0f;
  e.input_delays_ms = Eigen::MatrixXf::Constant(4, 3, 9.8f);
  e.theta_mv = {20.0f, 25.5f, 35.0f};
  const ResourceProfile profile = builtin_profile("loihi2");
  const NetworkSpec reference = test_support::hw_expert_spec(e);
  const CurrentForm mapped = map_to_current(reference, profile);
  ASSERT_DOUBLE_EQ(mapped.spec.partition.dt_ms, 0.2);
  const test_support::FixedConductanceParts f =
      test_support::fixed_parts(quantise_conductance(reference, mapped.spec, profile));
  const auto& x = f.excitatory;
  EXPECT_EQ(x.e_rest, -65 * 65536);
  EXPECT_EQ(x.e_exc, 0);
  EXPECT_EQ(x.e_inh, -100 * 65536);
  EXPECT_EQ(x.v_init, -105 * 65536);
  EXPECT_EQ(x.thresholds, (std::vector<std::int32_t>{-52 * 65536, -46 * 65536 - 32768, -37 * 65536}));
  EXPECT_EQ(x.conductance_shift, 13);
  EXPECT_EQ(x.membrane_multiplier, 33554);
  EXPECT_EQ(x.membrane_shift, 25);
  EXPECT_EQ(x.dge, 410);
  EXPECT_EQ(x.dgi, 819);
  EXPECT_EQ(x.substeps, 2);
  EXPECT_EQ(x.refractory_steps, 25);
  EXPECT_EQ(x.holdoff_steps, 250);
  const auto& y = f.inhibitory;
  EXPECT_EQ(y.thresholds, (std::vector<std::int32_t>{-40 * 65536}));
  EXPECT_EQ(y.v_reset, -45 * 65536);
  EXPECT_EQ(y.membrane_multiplier, 41943);
  EXPECT_EQ(y.membrane_shift, 22);
  EXPECT_EQ(y.refractory_steps, 10);
  EXPECT_EQ(y.holdoff_steps, 0);
  EXPECT_EQ(f.excitatory_to_inhibitory.mantissa, 166);
  EXPECT_EQ(f.excitatory_to_inhibitory.exponent, 3);
  EXPECT_EQ(f.inhibitory_to_excitatory.mantissa, 136);
  EXPECT_EQ(f.inhibitory_to_excitatory.exponent, 4);
  // Input weights: the largest (1.0 = 8192 units) needs exponent 0 (255 << 5 = 8160 is too small):
  // 1.0 -> 128 << 6, 0.25 -> 32 << 6; delays 9.8 ms -> 49 steps of 0.2 ms.
  EXPECT_EQ(f.input.exponent, 0);
  EXPECT_EQ(f.input.mantissas(0, 0), 128);
  EXPECT_EQ(f.input.mantissas(3, 2), 32);
  EXPECT_EQ(f.input.delay_steps(1, 1), 49);
  EXPECT_EQ(f.report.populations[0].scale_per_mv, 65536.0);
  EXPECT_NEAR(f.report.populations[0].membrane_relative_error, 33554.0 / 33554.432 - 1.0, 1e-12);
}

TEST(ConductanceQuantiser, NeedsProgrammableNeurons) {
  ExpertNetwork e = test_support::hw_expert_shape();
  e.input_weights = Eigen::MatrixXf::Constant(2, 2, 0.5f);
  e.input_delays_ms = Eigen::MatrixXf::Zero(2, 2);
  e.theta_mv = {20.0f, 20.0f};
  const ResourceProfile loihi1 = builtin_profile("loihi1");
  try {
    const NetworkSpec reference = test_support::hw_expert_spec(e);
    quantise_conductance(reference, map_to_current(reference, loihi1).spec, loihi1);
    FAIL() << "expected an error";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string(error.what()).find("needs programmable neurons; profile 'loihi1' has none"), std::string::npos)
        << error.what();
  }
}
