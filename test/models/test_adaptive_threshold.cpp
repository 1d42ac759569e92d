// LifCondAdaptive's extras: the threshold v > v_thresh + theta - theta_offset, theta's growth by
// theta_plus per spike and decay by (1 - dt / tau_theta) per step while learning (frozen
// otherwise), and the timer that spaces spikes by more than timer_threshold_ms / (timer_rate dt)
// steps.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::kDt;

struct Neuron {
  Partition partition{{.dt_ms = kDt}};
  Population<LifCondAdaptive>* exc;
  SpikeRasterMonitor* raster;

  explicit Neuron(const LifCondAdaptive::Parameters& p) {
    exc = &partition.add_population<LifCondAdaptive>("exc", 1, p);
    raster = &partition.monitor_spikes(*exc);
  }
  // One step with the membrane put at v first (the integration then moves it by ~dt/tau_m).
  void step_from(double v) {
    exc->state().v[0] = float(v);
    partition.step();
  }
  std::vector<Step> spike_steps() const {
    std::vector<Step> s;
    for (const SpikeEvent& e : raster->events()) s.push_back(e.step);
    return s;
  }
};

TEST(AdaptiveThreshold, ThresholdIsVThreshPlusThetaMinusOffset) {
  LifCondAdaptive::Parameters p;  // v_thresh -52, theta 20, offset 20: threshold -52 mV
  p.timer_threshold_ms = 0;       // no timer condition here
  Neuron n(p);
  n.partition.run_steps(5);
  n.step_from(-52.4);  // after integration -52.41: below
  EXPECT_TRUE(n.spike_steps().empty());
  n.step_from(-51.5);  // after integration -51.51: above
  EXPECT_EQ(n.spike_steps(), std::vector<Step>{6});
  n.partition.run_steps(100);  // past the refractory period
  n.exc->state().set_theta(0, 25.0);  // threshold -47 mV
  n.step_from(-51.5);
  n.step_from(-47.5);
  EXPECT_EQ(n.spike_steps().size(), 1u);
  n.step_from(-46.5);
  EXPECT_EQ(n.spike_steps().size(), 2u);
}

// Spikes forced at chosen steps while learning, with tau_theta = 20 ms so that theta's decay
// is visible (and the stored gain is folded back many times over 3000 steps):
//   theta(after step n) = theta0 d^(n + 1) + sum over spikes k <= n of theta_plus d^(n - k),
// d = 1 - dt / tau_theta (the decay happens in the integration, before the spike's increment).
TEST(AdaptiveThreshold, ThetaGrowsPerSpikeAndDecaysWhileLearning) {
  LifCondAdaptive::Parameters p;
  p.timer_threshold_ms = 0;
  p.tau_theta_ms = 20;
  p.theta_plus_mv = 0.5;
  p.theta_offset_mv = 0;  // threshold -52 + theta stays above rest however far theta decays
  Neuron n(p);
  n.partition.set_learning(true);
  const std::set<Step> forced{100, 300, 1000, 1060, 2500};
  const double d = 1.0 - kDt / p.tau_theta_ms;
  for (Step s = 0; s < 3000; ++s) {
    if (forced.count(s)) n.step_from(0.0);  // far above threshold
    else n.step_from(p.e_rest_mv);  // at rest: no spike
    double expected = p.theta_init_mv * std::pow(d, double(s + 1));
    for (Step k : forced)
      if (k <= s) expected += p.theta_plus_mv * std::pow(d, double(s - k));
    ASSERT_NEAR(n.exc->state().theta(0), expected, 1e-6 * (1 + expected)) << "step " << s;
    ASSERT_NEAR(n.exc->read(n.exc->variable_index("theta"), 0), expected, 1e-6 * (1 + expected));
  }
  EXPECT_EQ(n.spike_steps(), std::vector<Step>(forced.begin(), forced.end()));
}

TEST(AdaptiveThreshold, ThetaIsFrozenWithoutLearning) {
  LifCondAdaptive::Parameters p;
  p.timer_threshold_ms = 0;
  p.tau_theta_ms = 20;
  p.theta_plus_mv = 0.5;
  Neuron n(p);
  for (Step s = 0; s < 500; ++s) n.step_from(s % 100 == 0 ? 0.0 : p.e_rest_mv);
  EXPECT_EQ(n.spike_steps().size(), 5u);
  EXPECT_EQ(n.exc->state().theta(0), float(p.theta_init_mv));
}

TEST(AdaptiveThreshold, TimerSpacesSpikes) {
  // timer_rate 0.1 per ms, threshold 5: a spike needs more than 5 / (0.1 * 0.1) = 500 steps since
  // the last one (and since the start). Held far above threshold the neuron fires every 501 steps;
  // the 5 ms refractory period (50 steps) never binds.
  LifCondAdaptive::Parameters p;
  Neuron n(p);
  for (Step s = 0; s < 3000; ++s) n.step_from(0.0);
  const auto spikes = n.spike_steps();
  ASSERT_EQ(spikes.size(), 5u);
  EXPECT_EQ(spikes.front(), 500);
  for (std::size_t i = 1; i < spikes.size(); ++i) EXPECT_EQ(spikes[i] - spikes[i - 1], 501) << "spike " << i;
  // With a short timer the refractory period decides instead: v is frozen at v_reset for 50 steps.
  p.timer_threshold_ms = 0;
  Neuron fast(p);
  for (Step s = 0; s < 300; ++s) fast.step_from(0.0);
  const auto fast_spikes = fast.spike_steps();
  ASSERT_GE(fast_spikes.size(), 3u);
  for (std::size_t i = 1; i < fast_spikes.size(); ++i) EXPECT_EQ(fast_spikes[i] - fast_spikes[i - 1], 50) << "spike " << i;
}

}  // namespace
