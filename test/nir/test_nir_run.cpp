// NIR graphs lowered into networks and run (nir/lowering.hpp, nir/run.hpp), against NIR's own
// reference simulation: reference_expected.json and the sample fixtures (fixtures/nir/README.md).
#include <gtest/gtest.h>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/spike_list_source.hpp"
#include "neuroshard/nir/graph.hpp"
#include "neuroshard/nir/lowering.hpp"
#include "neuroshard/nir/run.hpp"
#include "peers.hpp"

namespace neuroshard::nir {
namespace {

using nlohmann::json;
using test_support::message_of;
using test_support::nir_fixtures;
using test_support::nir_peers;
using test_support::read_json_file;

// Every Output's counts and spike steps, and every spiking node's spike steps, are the reference's.
void expect_same_spikes(const json& ours, const json& reference) {
  ASSERT_FALSE(reference["outputs"].empty());
  for (const auto& [name, output] : reference["outputs"].items()) {
    EXPECT_EQ(ours["outputs"][name]["counts"], output["counts"]) << name;
    EXPECT_EQ(ours["outputs"][name]["spike_steps"], output["spike_steps"]) << name;
  }
  for (const auto& [name, node] : reference["nodes"].items()) {
    EXPECT_EQ(ours["nodes"][name]["spike_counts"], node["spike_counts"]) << name;
    EXPECT_EQ(ours["nodes"][name]["spike_steps"], node["spike_steps"]) << name;
  }
}

TEST(NirRun, TheReferenceGraphGivesTheExpectedSpikes) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const json expected = read_json_file(nir_peers() / "reference_expected.json");
  const json ours = run_nir(nir_peers() / "reference_graph.nir", read_json_file(nir_peers() / "reference_input.json"));
  expect_same_spikes(ours, expected);
  EXPECT_EQ(ours["outputs"]["output"]["counts"], (json{9.0, 4.0}));
  // The membrane potentials too, to float32 sums of the weights.
  for (const char* node : {"cubalif", "lif"})
    for (std::size_t k = 0; k < 2; ++k)
      EXPECT_NEAR(ours["nodes"][node]["v_final"][k].get<double>(), expected["nodes"][node]["v_final"][k].get<double>(), 1e-6);
}

class NirSample : public testing::TestWithParam<const char*> {};

TEST_P(NirSample, SpikesAreThoseOfSimulateNir) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const std::string sample = GetParam();
  const json expected = read_json_file(nir_fixtures() / (sample + ".expected.json"));
  const json ours = run_nir(nir_peers() / "samples" / (sample + ".nir"), read_json_file(nir_fixtures() / (sample + ".input.json")));
  expect_same_spikes(ours, expected);
}

INSTANTIATE_TEST_SUITE_P(Samples, NirSample,
                         testing::Values("lif_norse", "lif_rockpool", "two_lif_neurons", "braille_noDelay_bias_zero",
                                         "braille_noDelay_noBias_subtract"));

TEST(NirRun, TheReferenceGraphLowersToASpec) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const NetworkSpec spec = load_nir(nir_peers() / "reference_graph.nir", 1e-3);
  EXPECT_EQ(spec.partition.schedule, Schedule::ByPopulation);
  EXPECT_DOUBLE_EQ(spec.partition.dt_ms, 1.0);
  ASSERT_EQ(spec.populations.size(), 4u);  // input, cubalif, lif, output: the operators are projections
  EXPECT_TRUE(spec.population("input").model.is<models::SpikeListSource>());
  EXPECT_TRUE(spec.population("cubalif").model.is<models::NirCubaLif>());
  EXPECT_TRUE(spec.population("lif").model.is<models::NirLif>());
  EXPECT_TRUE(spec.population("output").model.is<models::NirReadout>());
  // The Delay of 2 and 3 steps on cubalif -> lif: one projection per delay.
  int delayed = 0;
  for (const auto& j : spec.projections)
    if (j.source == "cubalif" && j.target == "lif") {
      const double d = j.wiring.connectivity<models::Dense>().delay_ms;
      EXPECT_TRUE(d == 2.0 || d == 3.0) << d;
      ++delayed;
    }
  EXPECT_EQ(delayed, 2);
  // cubalif -> lin_rec -> cubalif closes a cycle: its step is the one a projection into the
  // population itself takes, so no delay of its own.
  EXPECT_EQ(spec.projection("cubalif", "cubalif").wiring.connectivity<models::Dense>().delay_ms, 0.0);
}

TEST(NirRun, RefusesTheConvolutionalSampleNamingTheNode) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const std::string m = message_of<NirError>([] { load_nir(nir_peers() / "samples" / "cnn_sinabs.nir", 1e-3); });
  EXPECT_NE(m.find("cnn_sinabs.nir: node '0' has type Conv2d"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(NirRun, RefusesTheInvalidSample) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  EXPECT_THROW(load_nir(nir_peers() / "samples" / "INVALID_braille_noDelay_bias_zero_subgraph.nir", 1e-4), NirError);
}

Graph one_lif(const char* feeding_type) {
  Graph g;
  g.add("in", "Input").set("shape", Array::vector({1}, true));
  g.add("op", feeding_type);
  Node& lif = g.add("lif", "LIF");
  for (const char* p : {"tau", "r", "v_threshold"}) lif.set(p, Array::vector({1}));
  lif.set("v_leak", Array::vector({0}));
  g.add("out", "Output").set("shape", Array::vector({1}, true));
  g.connect("in", "op");
  g.connect("op", "lif");
  g.connect("lif", "out");
  return g;
}

TEST(NirRun, RefusesNestedGraphsAndUnknownTypesByName) {
  const std::string nested = message_of<NirError>([] { lower(one_lif("NIRGraph"), 1e-3); });
  EXPECT_NE(nested.find("node 'op' is a nested NIRGraph"), std::string::npos) << nested;
  const std::string pool = message_of<NirError>([] { lower(one_lif("SumPool2d"), 1e-3); });
  EXPECT_NE(pool.find("node 'op' has type SumPool2d"), std::string::npos) << pool;
}

TEST(NirRun, RefusesMismatchedSizesNamingTheEdge) {
  Graph g = one_lif("Linear");
  for (auto& n : g.nodes)
    if (n.name == "op") n.set("weight", Array::matrix(1, 2, {1, 1}));
  const std::string m = message_of<NirError>([&] { lower(g, 1e-3); });
  EXPECT_NE(m.find("edge ('in', 'op')"), std::string::npos) << m;
}

TEST(NirRun, AScaleAndAnAffineBiasActInTheSameStep) {
  // in -> Scale(3) -> lif (tau = r = 1, dt = 0.5, threshold 1): an input spike at step 0 gives
  // v = 0.5 * 3 = 1.5 > 1 at step 0; with an Affine of bias 4 and weight 0, v = 0.5 * 4 = 2 at
  // step 0 and every step after (reset to 0 each time).
  Graph scaled = one_lif("Scale");
  scaled.nodes[1].set("scale", Array::vector({3}));
  NetworkSpec spec = lower(scaled, 0.5, 1.0);
  Step steps = set_inputs(spec, json{{"steps", 3}, {"inputs", {{"in", {{1}, {0}, {0}}}}}});
  EXPECT_EQ(run(spec, steps)["nodes"]["lif"]["spike_steps"], (json{{0}}));

  Graph biased = one_lif("Affine");
  biased.nodes[1].set("weight", Array::matrix(1, 1, {0}));
  biased.nodes[1].set("bias", Array::vector({4}));
  spec = lower(biased, 0.5, 1.0);
  steps = set_inputs(spec, json{{"steps", 3}});
  EXPECT_EQ(run(spec, steps)["nodes"]["lif"]["spike_steps"], (json{{0, 1, 2}}));
}

TEST(NirRun, AnLiOutputIsItsPotential) {
  // in -> LI (tau = r = 1, dt = 0.5) -> out: the Output holds v after each step, as the reference's.
  Graph g;
  g.add("in", "Input").set("shape", Array::vector({1}, true));
  Node& li = g.add("li", "LI");
  li.set("tau", Array::vector({1}));
  li.set("r", Array::vector({1}));
  li.set("v_leak", Array::vector({0}));
  g.add("out", "Output").set("shape", Array::vector({1}, true));
  g.connect("in", "li");
  g.connect("li", "out");
  NetworkSpec spec = lower(g, 0.5, 1.0);
  const Step steps = set_inputs(spec, json{{"steps", 3}, {"inputs", {{"in", {{"events", {{0, 0}}}}}}}});
  const json out = run(spec, steps)["outputs"]["out"];
  EXPECT_DOUBLE_EQ(out["counts"][0].get<double>(), 0.5 + 0.25 + 0.125);  // v = 0.5, 0.25, 0.125
  EXPECT_EQ(out["spike_steps"], (json{{0, 1, 2}}));
}

TEST(NirRun, RefusesInputsThatAreNotSpikes) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  NetworkSpec spec = load_nir(nir_peers() / "reference_graph.nir", 1e-3);
  const std::string two = message_of<NirError>(
      [&] { set_inputs(spec, json{{"steps", 2}, {"inputs", {{"input", {{0, 2, 0}, {0, 0, 0}}}}}}); });
  EXPECT_NE(two.find("value 2 at step 0, index 1"), std::string::npos) << two;
  const std::string unknown = message_of<NirError>([&] { set_inputs(spec, json{{"steps", 2}, {"inputs", {{"x", json::array()}}}}); });
  EXPECT_NE(unknown.find("'x'"), std::string::npos) << unknown;
  EXPECT_THROW(set_inputs(spec, json{{"steps", 2}, {"inputs", {{"input", {{"events", {{5, 0}}}}}}}}), NirError);
  EXPECT_THROW(run_step(json::object()), NirError);
}

}  // namespace
}  // namespace neuroshard::nir
