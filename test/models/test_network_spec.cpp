// A network as data (NetworkSpec): a partition built from a spec computes what the same network
// declared piece by piece computes; a trained partition reads back into a spec holding what it
// learned; bad specs are refused naming the part at fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "../support/error_message.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::message_of;

constexpr std::size_t kInputs = 30, kNeurons = 6;

Dense input_synapses() {
  RandomStream rng(5, {1});
  Eigen::MatrixXf w(kInputs, kNeurons), d(kInputs, kNeurons);
  for (Eigen::Index k = 0; k < w.size(); ++k) w(k) = float(0.5 * rng.uniform());
  for (Eigen::Index k = 0; k < d.size(); ++k) d(k) = float(4.0 * rng.uniform());
  return {w, d};
}

const PartitionConfig kConfig{.dt_ms = 0.1, .seed = 3, .max_delay_ms = 5.0};
const LifCondAdaptive::Parameters kExc{.theta_plus_mv = 0.5, .tau_theta_ms = 1e4};

NetworkSpec small_spec() {
  NetworkSpec spec{.partition = kConfig};
  spec.add_population<PoissonSource>("input", kInputs);
  spec.add_population<LifCondAdaptive>("exc", kNeurons, kExc);
  spec.add_population<LifCond>("inh", kNeurons);
  spec.connect("input", "exc", "ge", input_synapses(), TraceStdp{});
  spec.connect("exc", "inh", "ge", OneToOne{10.f});
  spec.connect("inh", "exc", "gi", AllToAllButSelf{15.f});
  spec.monitor({MonitorKind::SpikeCounts, "exc"});
  return spec;
}

// Learns for 300 ms at 60 Hz per input; returns the excitatory spike counts.
std::vector<std::uint32_t> train(Partition& p, SpikeCountMonitor& counts) {
  p.set_learning(true);
  p.population_as<PoissonSource>("input").state().set_all(60.f);
  p.run(300);
  return {counts.counts().begin(), counts.counts().end()};
}

TEST(NetworkSpec, APartitionBuiltFromASpecComputesWhatTheDeclaredOneDoes) {
  Partition declared(kConfig);
  auto& input = declared.add_population<PoissonSource>("input", kInputs);
  auto& exc = declared.add_population<LifCondAdaptive>("exc", kNeurons, kExc);
  auto& inh = declared.add_population<LifCond>("inh", kNeurons);
  auto& plastic = declared.connect(input, exc, "ge", input_synapses(), TraceStdp{});
  declared.connect(exc, inh, "ge", OneToOne{10.f});
  declared.connect(inh, exc, "gi", AllToAllButSelf{15.f});
  auto& declared_counts = declared.monitor_spike_counts(exc);

  Partition built(small_spec());
  const auto expected = train(declared, declared_counts);
  const auto counts = train(built, built.monitor_as<SpikeCountMonitor>(0));
  EXPECT_EQ(counts, expected);
  EXPECT_GT(std::accumulate(counts.begin(), counts.end(), 0u), 0u) << "the network fired";
  const auto& built_plastic = dynamic_cast<const MatrixProjection<TraceStdp>&>(*built.projections().front());
  EXPECT_TRUE(dense_weights(built_plastic.matrix()).isApprox(dense_weights(plastic.matrix()), 0.f));
}

TEST(NetworkSpec, ATrainedPartitionReadsBackIntoASpecOfWhatItLearned) {
  Partition trained(small_spec());
  train(trained, trained.monitor_as<SpikeCountMonitor>(0));
  const NetworkSpec learned = trained.spec();

  const auto& exc = trained.population_as<LifCondAdaptive>("exc");
  const auto* theta = learned.population("exc").find_values("theta");
  ASSERT_NE(theta, nullptr);
  ASSERT_EQ(theta->values.size(), kNeurons);
  bool theta_grew = false;
  for (Index j = 0; j < kNeurons; ++j) {
    EXPECT_EQ(theta->values[j], exc.state().theta(j)) << "neuron " << j;
    theta_grew |= theta->values[j] > kExc.theta_init_mv;
  }
  EXPECT_TRUE(theta_grew) << "learning changed theta, so the read-back is not the initial value";

  const auto& plastic = dynamic_cast<const MatrixProjection<TraceStdp>&>(*trained.projections().front());
  const Dense& weights = learned.projection("input", "exc").wiring.connectivity<Dense>();
  EXPECT_TRUE(weights.weights.isApprox(dense_weights(plastic.matrix()), 0.f));
  EXPECT_FALSE(weights.weights.isApprox(input_synapses().weights, 1e-6f)) << "STDP changed the weights";
  // Delays come back as the whole steps the synapses hold: within half a step of those given.
  const Eigen::MatrixXf delay_error = (weights.delays_ms - input_synapses().delays_ms).cwiseAbs();
  EXPECT_LE(delay_error.maxCoeff(), 0.05f + 1e-5f);
  EXPECT_GT(delay_error.maxCoeff(), 0.f) << "the given delays were not whole steps";
  EXPECT_TRUE(learned.projection("input", "exc").wiring.has_rule<TraceStdp>());
  EXPECT_EQ(learned.monitors.size(), 1u);

  // The read-back spec builds a partition in the trained state.
  Partition rebuilt(learned);
  const auto& again = rebuilt.population_as<LifCondAdaptive>("exc");
  for (Index j = 0; j < kNeurons; ++j) EXPECT_FLOAT_EQ(again.state().theta(j), exc.state().theta(j));
  const auto& rebuilt_plastic = dynamic_cast<const MatrixProjection<TraceStdp>&>(*rebuilt.projections().front());
  EXPECT_TRUE(dense_weights(rebuilt_plastic.matrix()).isApprox(weights.weights, 0.f));
  const auto delays = rebuilt_plastic.matrix().delays(), trained_delays = plastic.matrix().delays();
  EXPECT_TRUE(std::equal(delays.begin(), delays.end(), trained_delays.begin(), trained_delays.end()))
      << "the same delay steps";
}

TEST(NetworkSpec, AFrozenWiringBuildsStaticSynapsesThatKeepTheirWeights) {
  NetworkSpec spec = small_spec();
  auto& input = spec.projection("input", "exc");
  input.wiring = input.wiring.without_rule();
  EXPECT_FALSE(input.wiring.plastic());
  Partition frozen(spec);
  train(frozen, frozen.monitor_as<SpikeCountMonitor>(0));
  const auto* projection = dynamic_cast<const MatrixProjection<>*>(frozen.projections().front().get());
  ASSERT_NE(projection, nullptr) << "a frozen wiring builds a static matrix projection";
  EXPECT_TRUE(dense_weights(projection->matrix()).isApprox(input_synapses().weights, 0.f));
}

TEST(NetworkSpec, ModelAndConnectivityAreReadBackAsTheirOwnTypes) {
  const NetworkSpec spec = small_spec();
  const auto& exc = spec.population("exc").model;
  EXPECT_EQ(exc.name(), "lif_cond_adaptive");
  EXPECT_TRUE(exc.is<LifCondAdaptive>());
  EXPECT_EQ(exc.parameters<LifCondAdaptive>().theta_plus_mv, 0.5);
  const std::string wrong = message_of<ParameterError>([&] { exc.parameters<LifCond>(); });
  EXPECT_NE(wrong.find("'lif_cond_adaptive'"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("'lif_cond'"), std::string::npos) << wrong;
  EXPECT_EQ(spec.projection("exc", "inh").wiring.connectivity<OneToOne>().weight, 10.f);
  const std::string not_dense =
      message_of<ParameterError>([&] { spec.projection("exc", "inh").wiring.connectivity<Dense>(); });
  EXPECT_NE(not_dense.find("'one_to_one', not 'dense'"), std::string::npos) << not_dense;
}

TEST(NetworkSpec, BadSpecsAreRefusedNamingThePartAtFault) {
  NetworkSpec spec = small_spec();
  const std::string unknown = message_of<ParameterError>([&] { spec.connect("input", "exx", "ge", OneToOne{1.f}); });
  EXPECT_NE(unknown.find("'exx'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("input, exc, inh"), std::string::npos) << unknown;

  const std::string twice = message_of<ParameterError>([&] { spec.add_population<LifCond>("inh", 3); });
  EXPECT_NE(twice.find("'inh' is used twice"), std::string::npos) << twice;

  spec.population("exc").set_values("theta", {1.0, 2.0});
  const std::string count = message_of<ParameterError>([&] { Partition p(spec); });
  EXPECT_NE(count.find("2 values of 'theta'"), std::string::npos) << count;
  EXPECT_NE(count.find("(6)"), std::string::npos) << count;

  spec.population("exc").set_values("theta", std::vector<double>(kNeurons, 1.0));
  spec.population("inh").set_values("v", std::vector<double>(kNeurons, -60.0));
  const std::string unwritable = message_of<ParameterError>([&] { Partition p(spec); });
  EXPECT_NE(unwritable.find("'v' cannot be written"), std::string::npos) << unwritable;
  EXPECT_NE(unwritable.find("'inh'"), std::string::npos) << unwritable;

  NetworkSpec typed = small_spec();
  Partition p(typed);
  const std::string model = message_of<ParameterError>([&] { p.population_as<LifCond>("exc"); });
  EXPECT_NE(model.find("'exc' is of model 'lif_cond_adaptive', not 'lif_cond'"), std::string::npos) << model;
}

}  // namespace
