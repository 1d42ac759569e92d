// The conductance -> current mapping against values worked out by hand from the reference
// constants (vprsnn.md) and the formulas of docs/hardware.md.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "neuroshard/hw/current_mapping.hpp"

#include "../support/hw_expert_shape.hpp"
#include "../support/hw_forms.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

// 3 inputs, 2 excitatory neurons with theta 20 and 30 mV; the longest delay is 9.99 ms.
ExpertNetwork small_expert() {
  ExpertNetwork e = test_support::hw_expert_shape();
  e.name = "small";
  e.input_weights.resize(3, 2);
  e.input_weights << 0.5f, 1.0f, 0.25f, 0.0f, 0.1f, 0.75f;
  e.input_delays_ms.resize(3, 2);
  e.input_delays_ms << 0.0f, 9.99f, 0.3f, 5.0f, 0.1f, 2.5f;
  e.theta_mv = {20.f, 30.f};
  return e;
}

// The expert's float-current form, read back into its parts.
test_support::CurrentParts mapped(const ExpertNetwork& e, const ResourceProfile& profile, const MappingOptions& options = {}) {
  return test_support::current_parts(map_to_current(test_support::hw_expert_spec(e), profile, options));
}

}  // namespace

TEST(CurrentMapping, MatchesTheHandDerivedParameters) {
  const test_support::CurrentParts c = mapped(small_expert(), builtin_profile("loihi1"), {.mean_input_rate_hz = 0.0});
  // 9.99 ms is 100 steps of 0.1 ms (> 62) but 50 steps of 0.2 ms.
  EXPECT_DOUBLE_EQ(c.dt_ms, 0.2);
  EXPECT_EQ(c.report.max_delay_steps, 50);
  EXPECT_EQ(c.input_delay_steps(0, 1), 50);
  EXPECT_EQ(c.input_delay_steps(1, 0), 2);   // 0.3 / 0.2 = 1.5 -> 2
  EXPECT_EQ(c.input_delay_steps(2, 0), 1);   // 0.1 / 0.2 = 0.5 -> 1 (half away from zero)

  // Decays are the reference's Euler factors compounded over two reference steps.
  EXPECT_NEAR(c.excitatory.du, 1 - 0.9 * 0.9, 1e-12);
  EXPECT_NEAR(c.excitatory.dv, 1 - 0.999 * 0.999, 1e-12);
  EXPECT_NEAR(c.inhibitory.dv, 1 - 0.99 * 0.99, 1e-12);
  // Rest = reset for the excitatory neurons; the inhibitory ones rest 15 mV below their reset.
  EXPECT_DOUBLE_EQ(c.excitatory.bias, 0.0);
  EXPECT_NEAR(c.inhibitory.bias, -15 * (1 - 0.99 * 0.99), 1e-12);
  // Thresholds relative to reset: -52 + theta - 20 + 65; inhibitory -40 + 45.
  ASSERT_EQ(c.excitatory.thresholds.size(), 2u);
  EXPECT_NEAR(c.excitatory.thresholds[0], 13.0, 1e-9);
  EXPECT_NEAR(c.excitatory.thresholds[1], 23.0, 1e-9);
  EXPECT_NEAR(c.inhibitory.thresholds[0], 5.0, 1e-9);
  // Floors at the inhibitory reversal potential; initial voltages clipped to them.
  EXPECT_DOUBLE_EQ(c.excitatory.v_min, -35.0);
  EXPECT_DOUBLE_EQ(c.inhibitory.v_min, -40.0);
  EXPECT_DOUBLE_EQ(c.excitatory.v_init, -35.0);
  EXPECT_DOUBLE_EQ(c.inhibitory.v_init, -40.0);

  // v_ref = (E_rest + mean threshold) / 2 = (-65 + (-72 + 25)) / 2 = -56 mV.
  EXPECT_NEAR(c.report.excitatory.v_ref_mv, -56.0, 1e-12);
  EXPECT_NEAR(c.report.inhibitory.v_ref_mv, -50.0, 1e-12);
  // Input weight -> (dt/tau_m) (E_exc - v_ref) (1 - F_ge) / (1 - f_ge) = 0.001 * 56 * 1.9 per unit.
  EXPECT_NEAR(c.input_weights(0, 0), 0.5 * 0.1064, 1e-6);
  EXPECT_NEAR(c.input_weights(0, 1), 0.1064, 1e-6);
  EXPECT_FLOAT_EQ(c.input_weights(1, 1), 0.0f);
  // Inhibition, charge-preserving onto the tau_ge current: 17 * 0.001 * (-44) * 0.19 / 0.2.
  EXPECT_NEAR(c.report.inhibition_charge_factor, 0.95, 1e-12);
  EXPECT_NEAR(c.inhibitory_to_excitatory, -0.7106, 1e-6);
  // E -> I: 10.4 * (0.1 / 10) * (0 - (-50)) * 1.9.
  EXPECT_NEAR(c.excitatory_to_inhibitory, 9.88, 1e-5);

  // Refractory holds: round(5 / 0.2) - 1 = 24 and round(2 / 0.2) - 1 = 9; on Loihi 1 the 50 ms
  // timer (250 steps) stretches the excitatory hold to the 63-step limit.
  EXPECT_EQ(c.inhibitory.refractory_steps, 9);
  EXPECT_EQ(c.excitatory.refractory_steps, 63);
  EXPECT_EQ(c.excitatory.holdoff_steps, 0);
  EXPECT_NE(c.report.timer.find("approximated"), std::string::npos);
}

TEST(CurrentMapping, MeanConductanceStaysInTheLeak) {
  // Mean weight sum (0.85 + 1.75) / 2 = 1.3; at 40 Hz the mean conductance is
  // 40e-3 Hz/ms x 0.1 ms x 1.3 / (1 - 0.9) = 0.052.
  const test_support::CurrentParts c = mapped(small_expert(), builtin_profile("loihi1"), {.mean_input_rate_hz = 40.0});
  EXPECT_NEAR(c.report.excitatory.mean_conductance, 0.052, 1e-7);  // float weights
  const double f = 1 - 0.001 * 1.052;
  EXPECT_NEAR(c.excitatory.dv, 1 - f * f, 1e-10);
  // Resting potential: (E_rest - v_reset + g (v_ref - v_reset)) / (1 + g) = 0.052 x 9 / 1.052 mV.
  EXPECT_NEAR(c.report.excitatory.resting_mv, 0.052 * 9 / 1.052, 1e-6);
  EXPECT_NEAR(c.excitatory.bias, 0.052 * 9 / 1.052 * (1 - f * f), 1e-9);
  // The inhibitory neurons and the current jumps do not change.
  EXPECT_NEAR(c.inhibitory.dv, 1 - 0.99 * 0.99, 1e-12);
  EXPECT_NEAR(c.input_weights(0, 1), 0.1064, 1e-6);
  // Default: mid-grey, 127.5 / 4 Hz.
  EXPECT_DOUBLE_EQ(mapped(small_expert(), builtin_profile("loihi1")).report.mean_input_rate_hz, 31.875);
}

TEST(CurrentMapping, ProgrammableNeuronsKeepTheTimer) {
  const test_support::CurrentParts c = mapped(small_expert(), builtin_profile("loihi2"));
  EXPECT_EQ(c.excitatory.refractory_steps, 24);
  EXPECT_EQ(c.excitatory.holdoff_steps, 250);  // spikes need more than 50 ms between them
  EXPECT_NE(c.report.timer.find("hold-off"), std::string::npos);
}

TEST(CurrentMapping, OptionsChangeTheApproximation) {
  const auto loihi1 = builtin_profile("loihi1");
  EXPECT_THROW(mapped(small_expert(), loihi1, {.timer = TimerPolicy::HoldOff}), ParameterError);

  const test_support::CurrentParts dropped = mapped(small_expert(), loihi1, {.timer = TimerPolicy::Drop});
  EXPECT_EQ(dropped.excitatory.refractory_steps, 24);
  EXPECT_EQ(dropped.excitatory.holdoff_steps, 0);

  const test_support::CurrentParts no_floor = mapped(small_expert(), loihi1, {.reversal_floor = false});
  EXPECT_TRUE(std::isinf(no_floor.excitatory.v_min));
  EXPECT_DOUBLE_EQ(no_floor.excitatory.v_init, -40.0);

  const test_support::CurrentParts v_ref = mapped(small_expert(), loihi1, {.v_ref_excitatory_mv = -65.0});
  EXPECT_NEAR(v_ref.input_weights(0, 1), 0.001 * 65 * 1.9, 1e-6);

  // At the reference step the longest delay does not fit: clipped, and said so.
  const test_support::CurrentParts fine = mapped(small_expert(), loihi1, {.hw_dt_ms = 0.1});
  EXPECT_EQ(fine.report.delays_clipped, 1u);
  EXPECT_EQ(fine.input_delay_steps(0, 1), 62);
  EXPECT_FALSE(fine.report.notes.empty());
  EXPECT_NEAR(fine.excitatory.du, 0.1, 1e-12);

  EXPECT_THROW(mapped(small_expert(), loihi1, {.hw_dt_ms = 0.15}), ParameterError);
}

TEST(CurrentMapping, ValidatesTheDescription) {
  auto e = small_expert();
  e.theta_mv.pop_back();
  EXPECT_THROW(mapped(e, builtin_profile("loihi1")), ParameterError);
  e = small_expert();
  e.input_delays_ms.resize(2, 2);
  EXPECT_THROW(mapped(e, builtin_profile("loihi1")), ParameterError);
  // Weights are in [0, 1]: infinity, NaN and values above 1 are named with their index.
  using limits = std::numeric_limits<float>;
  for (const auto& [weight, text] :
       {std::pair{limits::infinity(), "inf"}, std::pair{limits::quiet_NaN(), "nan"}, std::pair{1.5f, "1.5"}}) {
    e = small_expert();
    e.input_weights(1, 0) = weight;
    try {
      mapped(e, builtin_profile("loihi1"));
      ADD_FAILURE() << "accepted " << text;
    } catch (const ParameterError& error) {
      EXPECT_NE(std::string(error.what()).find(std::string("input_weights(1, 0) = ") + text +
                                               ", expected a value in [0, 1]"), std::string::npos) << error.what();
    }
  }
}

TEST(CurrentMapping, AShortRefractoryLimitShortensTheHoldAndSaysSo) {
  ResourceProfile short_hold = builtin_profile("loihi1");
  short_hold.neurons.max_refractory_steps = 5;
  // The reference holds for 24 steps and its timer asks for 250: the profile allows only 5.
  const test_support::CurrentParts c = mapped(small_expert(), short_hold);
  EXPECT_EQ(c.excitatory.refractory_steps, 5);
  EXPECT_NE(c.report.timer.find("refractory hold shortened, to the profile's limit, from 24 to 5 steps"),
            std::string::npos) << c.report.timer;
  EXPECT_NE(mapped(small_expert(), builtin_profile("loihi1")).report.timer.find("stretched from 24 to 63"),
            std::string::npos);
}
