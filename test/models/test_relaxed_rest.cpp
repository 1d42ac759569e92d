// Partition::run_relaxed: a quiet stretch advanced in closed form. The conductance membrane must
// follow the forward-Euler recurrence it replaces (refractory freeze included); a rest after a
// stimulus must leave the small expert where stepping leaves it, within a microvolt, with the
// same spikes, weights and timers; and wherever the network is not quiet (input on, a spike in
// flight, a state trace, a neuron able to fire, a model without a closed form) nothing is
// relaxed and the run is bit for bit that of stepping.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../support/float_bits.hpp"
#include "../support/small_expert.hpp"
#include "../support/time_step.hpp"
#include "izhikevich.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::float_bits;
using neuroshard::test_support::kDt;

// `steps` forward-Euler steps of tau_m dv/dt = E_rest - v in double precision.
double euler(double v, double e_rest, double tau_m_ms, int steps) {
  for (int s = 0; s < steps; ++s) v += (e_rest - v) * (kDt / tau_m_ms);
  return v;
}

TEST(RelaxedRest, TheMembraneFollowsTheEulerRecurrenceAndTheRefractoryFreeze) {
  Partition relaxed({.dt_ms = kDt}), stepped({.dt_ms = kDt});
  auto& a = relaxed.add_population<LifCond>("inh", 3);
  auto& b = stepped.add_population<LifCond>("inh", 3);
  for (auto* p : {&a, &b}) {
    p->state().v = {-100.f, -47.5f, -60.f};
    p->state().refractory_left = {0, 40, 0};  // neuron 1 is frozen for 39 more steps
  }
  EXPECT_EQ(relaxed.run_steps_relaxed(1000), 1000);  // quiet from the start: no input, no conductance
  stepped.run_steps(1000);
  EXPECT_EQ(relaxed.now(), 1000);
  const LifCond::Parameters p{};
  EXPECT_NEAR(a.state().v[0], euler(-100.0, p.e_rest_mv, p.tau_m_ms, 1000), 1e-4);
  EXPECT_NEAR(a.state().v[1], euler(-47.5, p.e_rest_mv, p.tau_m_ms, 1000 - 39), 1e-4);
  EXPECT_EQ(a.state().v[2], -60.f);
  EXPECT_EQ(a.state().refractory_left, b.state().refractory_left);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.state().v[i], b.state().v[i], 1e-3) << i;
}

// The small expert: a stimulus with learning on, then a rest, stepped or relaxed.
struct RestingExpert : test_support::SmallExpert {
  SpikeRasterMonitor& exc_spikes = partition.monitor_spikes(exc);
  SpikeRasterMonitor& inh_spikes = partition.monitor_spikes(inh);

  RestingExpert()
      : SmallExpert({.dt_ms = kDt, .seed = 5, .max_delay_ms = 4.0, .flush_subnormals = true},
                    test_support::small_expert_input(6, 9, false)) {}

  void stimulate() {
    partition.set_learning(true);
    normalise_incoming(plastic.matrix(), 40.0);
    input.state().set_all(70.f);
    partition.run(200);
    input.state().set_all(0.f);
  }
};

TEST(RelaxedRest, ARestEndsWhereSteppingEndsWithinAMicrovolt) {
  RestingExpert relaxed, stepped;
  for (int presentation = 0; presentation < 3; ++presentation) {
    relaxed.stimulate();
    stepped.stimulate();
    const Step quiet_steps = relaxed.partition.run_relaxed(150);
    stepped.partition.run(150);
    // The rest is stepped until the last spikes have arrived and the conductances have decayed.
    EXPECT_GT(quiet_steps, 1000) << presentation;
    EXPECT_LT(quiet_steps, 1500) << presentation;
    ASSERT_EQ(relaxed.partition.now(), stepped.partition.now());
  }
  ASSERT_GT(stepped.exc_spikes.events().size(), 20u) << "the test needs spikes";
  EXPECT_EQ(relaxed.exc_spikes.events(), stepped.exc_spikes.events());
  EXPECT_EQ(relaxed.inh_spikes.events(), stepped.inh_spikes.events());
  EXPECT_EQ(float_bits(relaxed.plastic.matrix().weights()), float_bits(stepped.plastic.matrix().weights()));
  const auto &r = relaxed.exc.state(), &s = stepped.exc.state();
  EXPECT_EQ(r.since_spike, s.since_spike);
  EXPECT_EQ(r.refractory_left, s.refractory_left);
  for (std::size_t i = 0; i < r.v.size(); ++i) {
    EXPECT_NEAR(r.v[i], s.v[i], 1e-3) << i;  // stepping rounds at every step: ~40 ulps apart
    EXPECT_NEAR(relaxed.inh.state().v[i], stepped.inh.state().v[i], 1e-3) << i;
    EXPECT_NEAR(r.theta(static_cast<Index>(i)), s.theta(static_cast<Index>(i)), 1e-9 * s.theta(static_cast<Index>(i)));
    EXPECT_LE(std::fabs(r.ge[i]), kQuietConductance);
    EXPECT_LE(std::fabs(relaxed.inh.state().ge[i]), kQuietConductance);
  }
}

// A run that never relaxes must be that of stepping, bit for bit.
void expect_bitwise_equal(const RestingExpert& a, const RestingExpert& b) {
  EXPECT_EQ(a.exc_spikes.events(), b.exc_spikes.events());
  EXPECT_EQ(float_bits(a.plastic.matrix().weights()), float_bits(b.plastic.matrix().weights()));
  EXPECT_EQ(float_bits(a.exc.state().v), float_bits(b.exc.state().v));
  EXPECT_EQ(float_bits(a.exc.state().ge), float_bits(b.exc.state().ge));
  EXPECT_EQ(float_bits(a.inh.state().v), float_bits(b.inh.state().v));
}

TEST(RelaxedRest, WithInputOnNothingIsRelaxed) {
  RestingExpert relaxed, stepped;
  relaxed.stimulate();
  stepped.stimulate();
  relaxed.input.state().set_all(5.f);
  stepped.input.state().set_all(5.f);
  EXPECT_EQ(relaxed.partition.run_relaxed(150), 0);
  stepped.partition.run(150);
  expect_bitwise_equal(relaxed, stepped);
}

TEST(RelaxedRest, AStateTraceKeepsEveryStep) {
  RestingExpert relaxed, stepped;
  auto& trace = relaxed.partition.monitor_state(relaxed.exc, "v", {0});
  relaxed.stimulate();
  stepped.stimulate();
  EXPECT_EQ(relaxed.partition.run_relaxed(150), 0);
  stepped.partition.run(150);
  expect_bitwise_equal(relaxed, stepped);
  EXPECT_EQ(trace.steps_recorded(), 3500u);
}

TEST(RelaxedRest, ASpikeInFlightIsDeliveredFirst) {
  // Right after a stimulus the last input spikes are still on their way (delays up to 3 ms):
  // a 2 ms rest is stepped entirely.
  RestingExpert relaxed, stepped;
  relaxed.stimulate();
  stepped.stimulate();
  EXPECT_EQ(relaxed.partition.run_relaxed(2), 0);
  stepped.partition.run(2);
  expect_bitwise_equal(relaxed, stepped);
}

TEST(RelaxedRest, ANeuronAbleToFireAtRestKeepsItStepping) {
  // Threshold below the resting potential: the neuron fires again and again without input.
  Partition relaxed({.dt_ms = kDt}), stepped({.dt_ms = kDt});
  const LifCond::Parameters eager{.e_rest_mv = -60, .v_reset_mv = -70, .v_thresh_mv = -62, .v_init_mv = -65};
  auto& a = relaxed.add_population<LifCond>("eager", 2, eager);
  auto& b = stepped.add_population<LifCond>("eager", 2, eager);
  auto& counts = relaxed.monitor_spike_counts(a);
  EXPECT_EQ(relaxed.run_steps_relaxed(2000), 0);
  stepped.run_steps(2000);
  EXPECT_GT(counts.total(), 2u);
  EXPECT_EQ(float_bits(a.state().v), float_bits(b.state().v));
}

TEST(RelaxedRest, ANegativeThetaRisingTowardsZeroKeepsItStepping) {
  // theta = -6 mV decaying towards 0 while learning: the threshold rises from -66 to about -64.9 mV
  // over the stretch, above the resting -65 only at its end. v rises from -70 towards rest and
  // crosses the early, lower threshold after ~25 ms, so the stretch is not quiet.
  const LifCondAdaptive::Parameters rising{.v_thresh_mv = -40, .theta_offset_mv = 20, .tau_m_ms = 10,
                                           .v_init_mv = -70, .theta_init_mv = -6, .tau_theta_ms = 1000,
                                           .timer_threshold_ms = 0};
  Partition relaxed({.dt_ms = kDt}), stepped({.dt_ms = kDt});
  auto& a = relaxed.add_population<LifCondAdaptive>("exc", 1, rising);
  auto& b = stepped.add_population<LifCondAdaptive>("exc", 1, rising);
  auto& relaxed_counts = relaxed.monitor_spike_counts(a);
  auto& stepped_counts = stepped.monitor_spike_counts(b);
  relaxed.set_learning(true);
  stepped.set_learning(true);
  relaxed.run_steps_relaxed(2000);
  stepped.run_steps(2000);
  EXPECT_GT(stepped_counts.total(), 0u);
  EXPECT_EQ(relaxed_counts.total(), stepped_counts.total());
}

TEST(RelaxedRest, AModelWithoutAClosedFormIsNeverQuiet) {
  Partition partition({.dt_ms = kDt});
  partition.add_population<test_models::Izhikevich>("izh", 4);
  EXPECT_EQ(partition.run_steps_relaxed(500), 0);
  EXPECT_EQ(partition.now(), 500);
}

}  // namespace
