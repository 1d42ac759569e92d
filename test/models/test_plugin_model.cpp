// A neuron model defined outside the library (test/models/izhikevich.hpp) runs in a partition
// like the shipped ones: driven by a constant current or by a projection into its input port,
// watched by monitors, with its parameters validated. Firing is checked against a separate
// double-precision Euler loop of the textbook equations and against known Izhikevich behaviour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "../support/time_step.hpp"
#include "izhikevich.hpp"
#include "neuroshard/core/partition.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/spike_list_source.hpp"

namespace neuroshard::test_models {
namespace {

using neuroshard::test_support::kDt;

// The textbook equations in double, in the engine's order within a step: integrate, threshold,
// add arriving input (felt from the next step on), reset. `pulses` maps a step to the current
// jump arriving then.
std::vector<Step> euler_spikes(const Izhikevich::Parameters& p, Step steps, const std::map<Step, double>& pulses = {}) {
  double v = p.v_init_mv, u = p.b * p.v_init_mv, i_syn = 0.0;
  const double decay = std::exp(-kDt / p.tau_syn_ms);
  std::vector<Step> spikes;
  for (Step n = 0; n < steps; ++n) {
    const double dv = 0.04 * v * v + 5 * v + 140 - u + p.i_offset + i_syn;
    const double du = p.a * (p.b * v - u);
    v += kDt * dv;
    u += kDt * du;
    i_syn *= decay;
    const bool fired = v >= p.v_peak_mv;
    if (auto it = pulses.find(n); it != pulses.end()) i_syn += it->second;
    if (fired) {
      spikes.push_back(n);
      v = p.c_mv;
      u += p.d;
    }
  }
  return spikes;
}

std::vector<Step> steps_of(const SpikeRasterMonitor& monitor, Index neuron) {
  std::vector<Step> steps;
  for (const auto& e : monitor.events())
    if (e.neuron == neuron) steps.push_back(e.step);
  return steps;
}

std::vector<Step> intervals(const std::vector<Step>& spikes) {
  std::vector<Step> isi;
  for (std::size_t k = 1; k < spikes.size(); ++k) isi.push_back(spikes[k] - spikes[k - 1]);
  return isi;
}

void expect_same_spikes(const std::vector<Step>& got, const std::vector<Step>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k)
    EXPECT_LE(std::llabs(got[k] - want[k]), 1) << "spike " << k << ": step " << got[k] << ", Euler loop " << want[k];
}

// One neuron under a constant current for `duration_ms`; its spike steps.
std::vector<Step> constant_current_spikes(const Izhikevich::Parameters& p, double duration_ms) {
  Partition net({.dt_ms = kDt});
  auto& neuron = net.add_population<Izhikevich>("neuron", 1, p);
  auto& spikes = net.monitor_spikes(neuron);
  net.run(duration_ms);
  return steps_of(spikes, 0);
}

TEST(PluginModel, RegularSpikingUnderConstantCurrentAdaptsToTonicFiring) {
  const Izhikevich::Parameters rs{.i_offset = 10};  // a, b, c, d = 0.02, 0.2, -65, 8
  const auto spikes = constant_current_spikes(rs, 1000);
  expect_same_spikes(spikes, euler_spikes(rs, 10000));

  // Spike-frequency adaptation: u builds up over the first spikes, so the first interval is the
  // shortest and the intervals settle to a constant (tonic) value.
  const auto isi = intervals(spikes);
  ASSERT_GE(isi.size(), 10u);
  EXPECT_LT(isi.front(), 0.75 * isi.back());
  for (std::size_t k = 1; k < isi.size(); ++k) EXPECT_GE(isi[k], isi[k - 1] - 1) << "interval " << k;
  for (std::size_t k = isi.size() - 5; k < isi.size(); ++k) EXPECT_LE(std::llabs(isi[k] - isi.back()), 1);
}

TEST(PluginModel, ChatteringParametersFireInBursts) {
  const Izhikevich::Parameters ch{.c_mv = -50, .d = 2, .i_offset = 10};
  const auto spikes = constant_current_spikes(ch, 1000);
  expect_same_spikes(spikes, euler_spikes(ch, 10000));

  // Intervals fall into two separated groups: within a burst (a few ms) and between bursts.
  const auto isi = intervals(spikes);
  const auto longest = *std::max_element(isi.begin(), isi.end());
  std::size_t bursts = 1, in_burst = 0;
  for (Step gap : isi) {
    EXPECT_TRUE(gap < longest / 4 || gap > longest * 3 / 4) << "interval of " << gap << " steps is neither";
    if (gap > longest * 3 / 4) ++bursts; else ++in_burst;
  }
  EXPECT_GE(bursts, 10u);
  EXPECT_GE(in_burst, 2 * bursts) << "bursts should hold at least three spikes on average";
}

TEST(PluginModel, WithoutInputTheNeuronSettlesAtTheStableFixedPoint) {
  // With I = 0 the nullclines 0.04 v^2 + 5 v + 140 = u and u = b v cross at v = -70 and v = -50;
  // -70 mV (u = -14) is the stable resting state.
  Partition net({.dt_ms = kDt});
  auto& neuron = net.add_population<Izhikevich>("neuron", 1);
  auto& spikes = net.monitor_spike_counts(neuron);
  auto& v = net.monitor_state(neuron, "v", {0});
  auto& u = net.monitor_state(neuron, "u", {0});
  net.run(2000);
  EXPECT_EQ(spikes.total(), 0u);
  ASSERT_EQ(v.steps_recorded(), 20000u);
  EXPECT_NEAR(v.at(0, 0), -65 + kDt * (0.04 * 65 * 65 - 5 * 65 + 140 + 13), 1e-4) << "first Euler step by hand";
  EXPECT_NEAR(v.at(19999, 0), -70.0, 1e-2);
  EXPECT_NEAR(u.at(19999, 0), -14.0, 1e-2);
}

TEST(PluginModel, ProjectionDrivesTheCurrentPort) {
  // One source fires at 100 ms into two neurons at rest: the weak jump stays below threshold,
  // the strong one makes a spike a few ms later.
  const Izhikevich::Parameters rest{.v_init_mv = -70};
  const Step arrival = 1000;
  Partition net({.dt_ms = kDt});
  auto& source = net.add_population<models::SpikeListSource>("source", 1,
                                                             {.spikes = {{static_cast<double>(arrival) * kDt, 0}}});
  auto& neurons = net.add_population<Izhikevich>("neurons", 2, rest);
  Eigen::MatrixXf weights(1, 2);
  weights << 5.f, 20.f;
  net.connect(source, neurons, "i_syn", models::Dense{weights});
  auto& spikes = net.monitor_spikes(neurons);
  auto& current = net.monitor_state(neurons, "i_syn", {0, 1});
  net.run(300);

  // The jump lands in the port on its arrival step and decays with tau_syn from then on.
  EXPECT_FLOAT_EQ(current.at(arrival - 1, 1), 0.f);
  EXPECT_FLOAT_EQ(current.at(arrival, 0), 5.f);
  EXPECT_FLOAT_EQ(current.at(arrival, 1), 20.f);
  EXPECT_NEAR(current.at(arrival + 10, 1), 20.0 * std::exp(-10 * kDt / rest.tau_syn_ms), 1e-4);

  EXPECT_TRUE(steps_of(spikes, 0).empty());
  expect_same_spikes(steps_of(spikes, 0), euler_spikes(rest, 3000, {{arrival, 5.0}}));
  const auto strong = steps_of(spikes, 1);
  expect_same_spikes(strong, euler_spikes(rest, 3000, {{arrival, 20.0}}));
  ASSERT_FALSE(strong.empty());
  EXPECT_GT(strong.front(), arrival);
  EXPECT_LT(strong.front(), arrival + 50);
}

TEST(PluginModel, MonitorSeesTheReset) {
  const Izhikevich::Parameters rs{.i_offset = 10};
  Partition net({.dt_ms = kDt});
  auto& neuron = net.add_population<Izhikevich>("neuron", 1, rs);
  auto& spikes = net.monitor_spikes(neuron);
  auto& v = net.monitor_state(neuron, "v", {0});
  auto& u = net.monitor_state(neuron, "u", {0});
  net.run(300);
  ASSERT_GE(spikes.events().size(), 3u);
  for (const auto& e : spikes.events()) {
    const auto s = static_cast<std::size_t>(e.step);
    EXPECT_FLOAT_EQ(v.at(s, 0), -65.f) << "v is reset to c on a spike step";
    // u after the spike = u before + Euler increment + d; the increment is far below d.
    EXPECT_NEAR(u.at(s, 0) - u.at(s - 1, 0), rs.d, 0.1);
  }
  for (std::size_t s = 0; s < v.steps_recorded(); ++s) EXPECT_LT(v.at(s, 0), rs.v_peak_mv);
}

std::string parameter_error(const Izhikevich::Parameters& p) {
  Partition net({.dt_ms = kDt});
  try {
    net.add_population<Izhikevich>("bad", 1, p);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginModel, BadParametersRaiseErrorsNamingThem) {
  const std::string a = parameter_error({.a = -0.02});
  EXPECT_NE(a.find("a (recovery rate)"), std::string::npos) << a;
  EXPECT_NE(a.find("-0.02"), std::string::npos) << a;
  EXPECT_NE(a.find("'bad'"), std::string::npos) << "the population is named: " << a;
  EXPECT_NE(a.find("izhikevich"), std::string::npos) << "the model is named: " << a;

  const std::string c = parameter_error({.c_mv = 35});
  EXPECT_NE(c.find("c_mv"), std::string::npos) << c;
  EXPECT_NE(c.find("v_peak_mv"), std::string::npos) << c;

  const std::string tau = parameter_error({.tau_syn_ms = 0});
  EXPECT_NE(tau.find("tau_syn_ms"), std::string::npos) << tau;

  EXPECT_NE(parameter_error({.a = 20}).find("a dt must be < 1"), std::string::npos);
  EXPECT_EQ(parameter_error({}), "") << "the defaults are valid";
}

TEST(PluginModel, UnknownPortsAndVariablesAreNamed) {
  Partition net({.dt_ms = kDt});
  auto& source = net.add_population<models::SpikeListSource>("source", 1);
  auto& neuron = net.add_population<Izhikevich>("neuron", 1);
  try {
    net.connect(source, neuron, "ge", models::OneToOne{1.f});
    FAIL() << "connecting to a port the model does not have must throw";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'ge'"), std::string::npos) << what;
    EXPECT_NE(what.find("i_syn"), std::string::npos) << "the known ports are listed: " << what;
  }
  try {
    net.monitor_state(neuron, "w", {0});
    FAIL() << "monitoring a variable the model does not have must throw";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'w'"), std::string::npos) << what;
    EXPECT_NE(what.find("v, u, i_syn"), std::string::npos) << "the known variables are listed: " << what;
  }
}

}  // namespace
}  // namespace neuroshard::test_models
