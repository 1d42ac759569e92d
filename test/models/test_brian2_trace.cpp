// The reference network's models against Brian2: a 20-input, 10 excitatory + 10 inhibitory network
// with STDP and adaptive thresholds, built with the neuroshard API from the parameters, input,
// initial weights and delays stored in test/fixtures/brian2_trace/trace_<scenario>.json (made by
// make_trace.py there), must produce Brian2's spikes at Brian2's steps, and its final weights and final thresholds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neuroshard/models/all.hpp"

namespace neuroshard::models {
namespace {

using nlohmann::json;

json load_trace(const std::string& scenario) {
  const std::string path = std::string(NEUROSHARD_FIXTURES) + "/brian2_trace/trace_" + scenario + ".json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return json::parse(in);
}

LifCondAdaptive::Parameters excitatory_parameters(const json& p) {
  LifCondAdaptive::Parameters e;
  e.e_rest_mv = p.at("e_rest_mv");
  e.v_reset_mv = p.at("v_reset_mv");
  e.v_thresh_mv = p.at("v_thresh_mv");
  e.theta_offset_mv = p.at("theta_offset_mv");
  e.e_exc_mv = p.at("e_exc_mv");
  e.e_inh_mv = p.at("e_inh_mv");
  e.tau_m_ms = p.at("tau_m_ms");
  e.tau_ge_ms = p.at("tau_ge_ms");
  e.tau_gi_ms = p.at("tau_gi_ms");
  e.refractory_ms = p.at("refractory_ms");
  e.v_init_mv = p.at("v_init_mv");
  e.theta_init_mv = p.at("theta_init_mv");
  e.theta_plus_mv = p.at("theta_plus_mv");
  e.tau_theta_ms = p.at("tau_theta_ms");
  e.timer_rate = p.at("timer_rate");
  e.timer_threshold_ms = p.at("timer_threshold_ms");
  e.conductances = Integration::Euler;  // Brian2's method='euler'
  return e;
}

LifCond::Parameters inhibitory_parameters(const json& p) {
  LifCond::Parameters i;
  i.e_rest_mv = p.at("e_rest_mv");
  i.v_reset_mv = p.at("v_reset_mv");
  i.v_thresh_mv = p.at("v_thresh_mv");
  i.e_exc_mv = p.at("e_exc_mv");
  i.e_inh_mv = p.at("e_inh_mv");
  i.tau_m_ms = p.at("tau_m_ms");
  i.tau_ge_ms = p.at("tau_ge_ms");
  i.tau_gi_ms = p.at("tau_gi_ms");
  i.refractory_ms = p.at("refractory_ms");
  i.v_init_mv = p.at("v_init_mv");
  i.conductances = Integration::Euler;
  return i;
}

TraceStdp::Parameters stdp_parameters(const json& p) {
  TraceStdp::Parameters s;
  s.tau_pre_ms = p.at("tau_pre_ms");
  s.tau_post1_ms = p.at("tau_post1_ms");
  s.tau_post2_ms = p.at("tau_post2_ms");
  s.nu_pre = p.at("nu_pre");
  s.nu_post = p.at("nu_post");
  s.w_min = p.at("w_min");
  s.w_max = p.at("w_max");
  s.pre_sign = PreTermSign::Potentiate;  // the fixture's on_pre adds nu_pre * post1
  return s;
}

// Spike steps of every neuron, in time order.
using Trains = std::map<Index, std::vector<Step>>;

Trains trains_of(const json& events) {
  Trains trains;
  for (const auto& e : events) trains[e.at(1).get<Index>()].push_back(e.at(0).get<Step>());
  return trains;
}
Trains trains_of(const std::vector<SpikeEvent>& events) {
  Trains trains;
  for (const auto& e : events) trains[e.neuron].push_back(e.step);
  return trains;
}

// Pairs the k-th spike of each neuron in both runs; every pair must be at the same step.
std::size_t compare(const Trains& expected, const Trains& actual, const char* population) {
  std::size_t compared = 0;
  for (const auto& [neuron, got] : actual)
    EXPECT_TRUE(expected.count(neuron)) << population << " neuron " << neuron << " fired " << got.size()
                                        << " times; Brian2 never fired it";
  for (const auto& [neuron, want] : expected) {
    const auto it = actual.find(neuron);
    const std::vector<Step> got = it == actual.end() ? std::vector<Step>{} : it->second;
    EXPECT_EQ(got.size(), want.size()) << population << " neuron " << neuron << ": spike count";
    for (std::size_t k = 0; k < std::min(got.size(), want.size()); ++k, ++compared)
      if (got[k] != want[k]) {  // once trains part, every later spike differs: report the first
        ADD_FAILURE() << population << " neuron " << neuron << " spike " << k << ": step " << got[k]
                      << ", Brian2 step " << want[k];
        break;
      }
  }
  return compared;
}

// One simulated scenario: the fixture and what neuroshard made of it.
struct SimulatedTrace {
  json trace;
  std::unique_ptr<Partition> network;
  Population<LifCondAdaptive>* exc = nullptr;
  MatrixProjection<TraceStdp>* plastic = nullptr;
  SpikeRasterMonitor* exc_spikes = nullptr;
  SpikeRasterMonitor* inh_spikes = nullptr;
};

std::unique_ptr<SimulatedTrace> simulate(const std::string& scenario) {
  auto run = std::make_unique<SimulatedTrace>();
  run->trace = load_trace(scenario);
  const json& trace = run->trace;
  const json& p = trace.at("parameters");
  const double dt = p.at("dt_ms");
  const auto n_input = p.at("n_input").get<std::size_t>(), n_exc = p.at("n_exc").get<std::size_t>();

  SpikeListSource::Parameters input;
  for (const auto& s : trace.at("input_spikes")) input.spikes.push_back({s.at(0).get<Step>() * dt, s.at(1).get<Index>()});
  Eigen::MatrixXf weights(n_input, n_exc), delays_ms(n_input, n_exc);
  for (std::size_t i = 0; i < n_input; ++i)
    for (std::size_t j = 0; j < n_exc; ++j) {
      weights(i, j) = trace.at("initial_weights").at(i * n_exc + j).get<float>();
      delays_ms(i, j) = static_cast<float>(trace.at("delay_steps").at(i * n_exc + j).get<int>() * dt);
    }

  run->network = std::make_unique<Partition>(PartitionConfig{.dt_ms = dt});
  Partition& net = *run->network;
  auto& x = net.add_population<SpikeListSource>("input", n_input, input);
  auto& exc = net.add_population<LifCondAdaptive>("exc", n_exc, excitatory_parameters(p.at("excitatory")));
  auto& inh = net.add_population<LifCond>("inh", n_exc, inhibitory_parameters(p.at("inhibitory")));
  run->exc = &exc;
  run->plastic = &net.connect(x, exc, "ge", Dense{weights, delays_ms}, TraceStdp{stdp_parameters(p.at("stdp"))});
  net.connect(exc, inh, "ge", OneToOne{p.at("w_exc_to_inh").get<float>()});
  net.connect(inh, exc, "gi", AllToAllButSelf{p.at("w_inh_to_exc").get<float>()});
  run->exc_spikes = &net.monitor_spikes(exc);
  run->inh_spikes = &net.monitor_spikes(inh);
  net.set_learning(true);
  net.run(p.at("duration_ms").get<double>());
  return run;
}

// Each scenario is simulated once and shared by its tests.
class Brian2Trace : public ::testing::TestWithParam<std::string> {
 protected:
  static const SimulatedTrace& run() {
    static std::map<std::string, std::unique_ptr<SimulatedTrace>> runs;
    auto& slot = runs[GetParam()];
    if (!slot) slot = simulate(GetParam());
    return *slot;
  }
  static const json& trace() { return run().trace; }
};

TEST_P(Brian2Trace, FixtureIsRichEnoughToMeanSomething) {
  EXPECT_GE(trace().at("exc_spikes").size(), 50u);
  EXPECT_GE(trace().at("inh_spikes").size(), 50u);
  EXPECT_GE(trains_of(trace().at("exc_spikes")).size(), 5u) << "most excitatory neurons should fire";
}

TEST_P(Brian2Trace, ExcitatorySpikesAtBrian2Steps) {
  const auto expected = trains_of(trace().at("exc_spikes"));
  EXPECT_EQ(run().exc_spikes->events().size(), trace().at("exc_spikes").size());
  const std::size_t compared = compare(expected, trains_of(run().exc_spikes->events()), "excitatory");
  std::printf("%s excitatory: %zu Brian2 spikes, %zu compared step by step\n", GetParam().c_str(),
              trace().at("exc_spikes").size(), compared);
}

TEST_P(Brian2Trace, InhibitorySpikesAtBrian2Steps) {
  const auto expected = trains_of(trace().at("inh_spikes"));
  EXPECT_EQ(run().inh_spikes->events().size(), trace().at("inh_spikes").size());
  const std::size_t compared = compare(expected, trains_of(run().inh_spikes->events()), "inhibitory");
  std::printf("%s inhibitory: %zu Brian2 spikes, %zu compared step by step\n", GetParam().c_str(),
              trace().at("inh_spikes").size(), compared);
}

TEST_P(Brian2Trace, FinalWeightsMatch) {
  constexpr double tolerance = 1e-5;
  const auto n_exc = trace().at("parameters").at("n_exc").get<std::size_t>();
  const SynapseMatrix& m = run().plastic->matrix();
  ASSERT_EQ(m.size(), trace().at("final_weights").size());
  double worst = 0.0, largest_change = 0.0;
  for (std::uint32_t k = 0; k < m.size(); ++k) {
    const std::size_t brian_index = m.source(k) * n_exc + m.target(k);  // Brian2's synapse order
    const double want = trace().at("final_weights").at(brian_index);
    const double initial = trace().at("initial_weights").at(brian_index);
    worst = std::max(worst, std::abs(m.weights()[k] - want));
    largest_change = std::max(largest_change, std::abs(want - initial));
    EXPECT_NEAR(m.weights()[k], want, tolerance) << "synapse " << m.source(k) << " -> " << m.target(k);
  }
  // The tolerance is far below what learning did, so a wrong rule cannot pass.
  EXPECT_GT(largest_change, 100 * tolerance);
  std::printf("%s final weights: largest difference %.3g (largest learned change %.3g)\n", GetParam().c_str(), worst,
              largest_change);
}

TEST_P(Brian2Trace, FinalThetaMatches) {
  constexpr double tolerance_mv = 1e-4;
  const json& theta = trace().at("final_theta_mv");
  const double theta_init = trace().at("parameters").at("excitatory").at("theta_init_mv");
  const auto& exc = *run().exc;
  ASSERT_EQ(theta.size(), exc.size());
  double worst = 0.0, largest_change = 0.0;
  for (Index i = 0; i < exc.size(); ++i) {
    const double want = theta.at(i);
    worst = std::max(worst, std::abs(exc.state().theta(i) - want));
    largest_change = std::max(largest_change, std::abs(want - theta_init));
    EXPECT_NEAR(exc.state().theta(i), want, tolerance_mv) << "excitatory neuron " << i;
    EXPECT_NEAR(exc.read(exc.variable_index("theta"), i), want, tolerance_mv) << "theta read by name, neuron " << i;
  }
  EXPECT_GT(largest_change, 100 * tolerance_mv) << "theta should have adapted";
  std::printf("%s final theta: largest difference %.3g mV\n", GetParam().c_str(), worst);
}

// reference: the expert's constants (the 5 ms timer limits firing); refractory: both refractory
// periods decide spike steps, theta decays within the run.
INSTANTIATE_TEST_SUITE_P(Scenarios, Brian2Trace, ::testing::Values("reference", "refractory"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace neuroshard::models
