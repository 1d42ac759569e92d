// Networks and trained experts written as NIR graphs (nir/export.hpp, nir/expert_export.hpp).
// NirExpert writes, beside its checks, the files that NIR's own code checks next (the ctest tests
// nir_peer.expert_*, test/nir/CMakeLists.txt): expert.nir, expert-input.json, expert-run.json.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <iostream>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "../support/hw_forms.hpp"
#include "../support/small_expert.hpp"
#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/resource_profile.hpp"
#include "neuroshard/nir/expert_export.hpp"
#include "neuroshard/nir/export.hpp"
#include "neuroshard/nir/graph.hpp"
#include "neuroshard/nir/lowering.hpp"
#include "neuroshard/nir/run.hpp"
#include "peers.hpp"

namespace neuroshard::nir {
namespace {

using nlohmann::json;
using test_support::message_of;

// 64 inputs -> 16 excitatory neurons with per-input delays, trained-looking thresholds, the
// reference's neurons and couplings (ensemble::ExpertShape), mapped to its current form.
hw::CurrentForm small_current_form(bool per_source_delays) {
  const models::Dense input = test_support::small_expert_input(29, 1, per_source_delays);
  RandomStream rng(29, {2});
  std::vector<float> theta;
  for (int k = 0; k < 16; ++k) theta.push_back(float(20.0 + 10.0 * rng.uniform()));
  const NetworkSpec reference = ensemble::expert_spec({.inputs = 64, .excitatory = 16}, {.dt_ms = 0.1}, input, theta,
                                                      ensemble::ExpertDrive::Spikes, false);
  return hw::map_to_current(reference, hw::builtin_profile("loihi1"));
}

// Poisson-like input at `rate_hz` for `steps` steps of dt_ms, as events [step, input].
json input_events(std::size_t inputs, Step steps, double dt_ms, double rate_hz) {
  RandomStream rng(29, {3});
  json events = json::array();
  for (Step t = 0; t < steps; ++t)
    for (std::size_t i = 0; i < inputs; ++i)
      if (rng.uniform() < rate_hz * dt_ms / 1000.0) events.push_back({t, i});
  return events;
}

// The excitatory spike count of the current form itself (FloatCompartment, Schedule::ByPhase),
// its input replaced by the events.
std::uint64_t current_form_count(NetworkSpec current, const json& events, Step steps) {
  const double dt_ms = current.partition.dt_ms;
  models::SpikeListSource::Parameters spikes;
  for (const auto& e : events) spikes.spikes.push_back({e[0].get<double>() * dt_ms, e[1].get<Index>()});
  current.population("input").model = ModelSpec::of<models::SpikeListSource>(spikes);
  Partition partition(current);
  auto& counts = partition.monitor_spike_counts(partition.population("exc"));
  partition.run_steps(steps);
  return counts.total();
}

std::filesystem::path work_folder() {
  const std::filesystem::path folder = NEUROSHARD_NIR_WORK;
  std::filesystem::create_directories(folder);
  return folder;
}

struct ExpertRun {
  double graph_spikes;  // the exported graph's, run by nir run
  json input, run;
};

ExpertRun run_exported(const NetworkSpec& current, const std::filesystem::path& graph, Step steps) {
  write_expert_nir(current, graph);
  const double dt_ms = current.partition.dt_ms;
  const std::size_t inputs = current.population("input").size;
  json input{{"dt", dt_ms / 1000.0}, {"steps", steps},
             {"inputs", {{"input", {{"events", input_events(inputs, steps, dt_ms, 60.0)}}}}}};
  json ran = run_nir(graph, input);
  double total = 0;
  for (const auto& c : ran["outputs"]["output"]["counts"]) total += c.get<double>();
  return {total, std::move(input), std::move(ran)};
}

// The exported graph gives the current form's spike count within 5 %, its inhibitory refractory
// hold approximated, and the count of the current form without what NIR cannot express, exactly
// (but for rounding: float currents in the compartment, double in the graph).
TEST(NirExpert, ItsGraphRunsLikeTheCurrentForm) {
  const NetworkSpec current = small_current_form(true).spec;
  const Step steps = Step(std::llround(2000.0 / current.partition.dt_ms));  // 2 s
  const ExpertRun whole = run_exported(current, work_folder() / "expert.nir", steps);
  std::ofstream(work_folder() / "expert-input.json") << whole.input.dump();
  std::ofstream(work_folder() / "expert-run.json") << whole.run.dump();
  const json& events = whole.input["inputs"]["input"]["events"];
  const double current_form = double(current_form_count(current, events, steps));
  ASSERT_GT(current_form, 100.0);
  EXPECT_NEAR(whole.graph_spikes, current_form, 0.05 * current_form);

  const NetworkSpec bare = nir_expressible(current);
  const ExpertRun expressible = run_exported(bare, work_folder() / "expressible-expert.nir", steps);
  const double bare_form = double(current_form_count(bare, events, steps));
  EXPECT_NEAR(expressible.graph_spikes, bare_form, 0.01 * bare_form);
  std::cout << fmt::format("exported expert {} spikes, its current form {}; without what NIR lacks {} and {}\n",
                           whole.graph_spikes, current_form, expressible.graph_spikes, bare_form);
  RecordProperty("graph_spikes", std::to_string(whole.graph_spikes));
  RecordProperty("current_form_spikes", std::to_string(current_form));
}

TEST(NirExpert, TheGraphHasTheExpertsShape) {
  const hw::CurrentForm form = small_current_form(true);
  const test_support::CurrentParts expert = test_support::current_parts(form);
  const test_support::ScratchFolder folder("nir-export");
  write_expert_nir(form.spec, folder.path() / "e.nir");
  const Graph g = read_graph(folder.path() / "e.nir");
  EXPECT_EQ(g.node("input").type, "Input");
  EXPECT_EQ(g.node("exc").type, "CubaLIF");
  EXPECT_EQ(g.node("inh").type, "CubaLIF");
  EXPECT_EQ(g.node("output").type, "Output");
  EXPECT_EQ(g.node("input_to_exc").at("weight").shape, (std::vector<std::size_t>{16, 64}));  // (out, in)
  EXPECT_FLOAT_EQ(float(g.node("input_to_exc").at("weight").values[1 * 64 + 2]), expert.input_weights(2, 1));
  EXPECT_EQ(g.node("input_to_exc_delay").at("delay").values.size(), 64u);
  EXPECT_NEAR(g.node("input_to_exc_delay").at("delay").values[5], expert.input_delay_steps(5, 0) * expert.dt_ms / 1000, 1e-9);
  // Per-neuron thresholds, theta included, from the initial potential (NIR's v starts at 0);
  // time constants in seconds.
  const double v0 = std::max(expert.excitatory.v_init, expert.excitatory.v_min);
  ASSERT_LT(v0, 0.0);
  for (std::size_t k = 0; k < 16; ++k)
    EXPECT_NEAR(g.node("exc").at("v_threshold").values[k], expert.excitatory.thresholds[k] - v0, 1e-5);
  EXPECT_NEAR(g.node("exc").at("v_reset").values[0], -v0, 1e-5);
  EXPECT_LT(g.node("inh").at("v_reset").values[0], -std::max(expert.inhibitory.v_init, expert.inhibitory.v_min));
  EXPECT_NEAR(g.node("exc").at("tau_syn").values[0], expert.dt_ms / expert.excitatory.du / 1000, 1e-9);
  EXPECT_FLOAT_EQ(float(g.node("inh_to_exc").at("weight").values[1]), expert.inhibitory_to_excitatory);
  EXPECT_EQ(g.node("inh_to_exc").at("weight").values[0], 0.0);  // all but self
}

TEST(NirExpert, PerSynapseDelaysAreRefusedUnlessDropped) {
  const NetworkSpec current = small_current_form(false).spec;
  const test_support::ScratchFolder folder("nir-export");
  const std::string m = message_of<NirError>([&] { write_expert_nir(current, folder.path() / "e.nir"); });
  EXPECT_NE(m.find("projection input -> exc"), std::string::npos) << m;
  EXPECT_NE(m.find("--drop-delays"), std::string::npos) << m;
  const auto lost = write_expert_nir(current, folder.path() / "e.nir", {.drop_delays = true});
  EXPECT_NE(lost.back().find("dropped"), std::string::npos);
  EXPECT_FALSE(read_graph(folder.path() / "e.nir").find("input_to_exc_delay"));
}

// The export reads the current form's spec: the reference (conductance) spec, or a form without
// one of its parts, is refused naming the population or projection.
TEST(NirExport, AnExpertThatIsNotACurrentFormIsRefusedByName) {
  const test_support::ScratchFolder folder("nir-export");
  const models::Dense input = test_support::small_expert_input(29, 1, true);
  const NetworkSpec reference =
      ensemble::expert_spec({.inputs = 64, .excitatory = 16}, {.dt_ms = 0.1}, input, {}, ensemble::ExpertDrive::Spikes, false);
  std::string m = message_of<NirError>([&] { write_expert_nir(reference, folder.path() / "e.nir"); });
  EXPECT_NE(m.find("population 'exc' of the expert's current form is 'lif_cond_adaptive'"), std::string::npos) << m;

  NetworkSpec current = small_current_form(true).spec;
  std::erase_if(current.projections, [](const ProjectionSpec& j) { return j.source == "inh"; });
  m = message_of<NirError>([&] { write_expert_nir(current, folder.path() / "e.nir"); });
  EXPECT_NE(m.find("no projection inh -> exc"), std::string::npos) << m;
}

TEST(NirExport, RefusesModelsNirCannotExpress) {
  NetworkSpec spec;
  spec.add_population<models::SpikeListSource>("in", 2);
  spec.add_population<models::LifCond>("cond", 2);
  const std::string m = message_of<NirError>([&] { to_graph(spec); });
  EXPECT_NE(m.find("population 'cond' (lif_cond)"), std::string::npos) << m;
}

TEST(NirExport, ASpecReadFromAGraphIsWrittenBackAndRunsTheSame) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const test_support::ScratchFolder folder("nir-export");
  const json input = test_support::read_json_file(test_support::nir_peers() / "reference_input.json");
  write_nir(load_nir(test_support::nir_peers() / "reference_graph.nir", 1e-3), folder.path() / "again.nir");
  const json first = run_nir(test_support::nir_peers() / "reference_graph.nir", input);
  const json again = run_nir(folder.path() / "again.nir", input);
  EXPECT_EQ(again["outputs"], first["outputs"]);
  EXPECT_EQ(again["nodes"]["lif"]["spike_steps"], first["nodes"]["lif"]["spike_steps"]);
}

}  // namespace
}  // namespace neuroshard::nir
