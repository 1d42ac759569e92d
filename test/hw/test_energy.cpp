// Operation counts and their price against sums worked out by hand, and the counts of a whole
// expert against the engine's own synaptic event counter.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/energy_model.hpp"
#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/hw/operation_counter.hpp"
#include "neuroshard/hw/presentation.hpp"
#include "neuroshard/models/spike_list_source.hpp"

#include "../support/hw_expert_shape.hpp"
#include "../support/hw_forms.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

FixedCompartment::Parameters silent() {
  FixedCompartment::Parameters p;
  p.threshold_mantissas = {fixed::kThresholdMantissaMax};
  return p;
}

// input (2, host) -> exc (n) dense, run for `steps`; spikes: source 0 at step 0, source 1 at steps 0 and 2.
ActivityRecord count_small(const ResourceProfile& profile, std::size_t n, Step steps, Allocation& allocation) {
  NetworkGraph g{"small"};
  const auto in = g.add_population({"input", 2, true});
  const auto exc = g.add_population({"exc", n});
  g.add_dense("input -> exc", in, exc, {8, false, false, false});
  allocation = allocate(std::span<const NetworkGraph>(&g, 1), profile);

  Partition partition({.dt_ms = 1.0});
  auto& input = partition.add_population<models::SpikeListSource>("input", 2, {{{0.0, 0}, {0.0, 1}, {2.0, 1}}});
  auto& cx = partition.add_population<FixedCompartment>("exc", n, silent());
  partition.connect(input, cx, "a_in", FixedDense{IntMatrix::Constant(2, Eigen::Index(n), 10)});
  OperationCounter counter(partition, g, allocation, 0, profile);
  for (Step s = 0; s < steps; ++s) {
    partition.step();
    counter.record();
  }
  return counter.activity();
}

}  // namespace

TEST(Energy, OneCoreByHand) {
  const ResourceProfile p = builtin_profile("loihi1");
  Allocation a;
  const ActivityRecord r = count_small(p, 3, 4, a);
  const OperationCounts& n = r.counts;
  EXPECT_EQ(n.steps, 4u);
  EXPECT_EQ(n.input_spikes, 3u);
  EXPECT_EQ(n.synaptic_ops, 9u);       // 3 spikes x 3 synapses
  EXPECT_EQ(n.messages, 3u);           // one destination core per spike
  EXPECT_EQ(n.messages_in_tile, 3u);   // the host enters at tile (0, 0), where core 0 is
  // Step 0: nothing has arrived yet (3 inactive); steps 1-3 have input or state (9 active).
  EXPECT_EQ(n.neuron_updates_inactive, 3u);
  EXPECT_EQ(n.neuron_updates_active, 9u);
  // Busiest core per step: 6 x 3.5 + 3 x 5.3 = 36.9; 3 x 8.4 = 25.2; 3 x 3.5 + 25.2 = 35.7; 25.2.
  ASSERT_EQ(r.step_busy_ns.size(), 4u);
  EXPECT_NEAR(r.step_busy_ns[0], 36.9, 1e-9);
  EXPECT_NEAR(r.step_busy_ns[1], 25.2, 1e-9);
  EXPECT_NEAR(r.step_busy_ns[2], 35.7, 1e-9);
  EXPECT_NEAR(r.step_busy_ns[3], 25.2, 1e-9);

  const CostReport c = price(r, p, a.chips, tiles_in_use(a), 2);
  // 9 x 23.6 + 9 x 81 + 3 x 52 + 3 x 1.7 = 212.4 + 729 + 156 + 5.1 = 1102.5 pJ.
  EXPECT_NEAR(c.dynamic_energy_j(), 1102.5e-12, 1e-18);
  EXPECT_NEAR(c.dynamic_j.synaptic_ops, 212.4e-12, 1e-18);
  // 123 ns of work + 4 barriers of 113 ns (one tile) = 575 ns.
  EXPECT_NEAR(c.latency_s(), 575e-9, 1e-15);
  EXPECT_NEAR(c.static_energy_j(), 0.104 * 575e-9, 1e-18);
  EXPECT_NEAR(c.total_energy_j(), 1102.5e-12 + 0.104 * 575e-9, 1e-18);
  EXPECT_NEAR(c.per_query(c.dynamic_energy_j()), 551.25e-12, 1e-18);
  EXPECT_NEAR(c.per_step(c.latency_s()), 575e-9 / 4, 1e-15);
  const auto j = c.to_json();
  EXPECT_EQ(j["counts"]["synaptic_ops"], 9);
  EXPECT_NEAR(j["per_query"]["latency_s"].get<double>(), 287.5e-9, 1e-15);
  EXPECT_NE(c.to_table().find("per query"), std::string::npos);
}

TEST(Energy, HopsBetweenTiles) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.compartments = 1;      // each neuron its own core ...
  p.chip.cores_per_tile = 1;    // ... and its own tile: cores 0 and 1 sit at tiles (0, 0) and (1, 0)
  p.chip.tiles_x = 32;
  Allocation a;
  const ActivityRecord r = count_small(p, 2, 3, a);
  const OperationCounts& n = r.counts;
  EXPECT_EQ(n.messages, 6u);           // 3 input spikes x 2 destination cores
  EXPECT_EQ(n.messages_in_tile, 3u);   // to core 0
  EXPECT_EQ(n.hops_east_west, 3u);     // to core 1, one hop each
  EXPECT_EQ(n.hops_north_south, 0u);
  EXPECT_EQ(n.synaptic_ops, 6u);
  // The host sends its messages serially: step 0 has 2 x 2.1 + 2 x 4.1 = 12.4 ns on its lane,
  // more than either core (2 x 3.5 + 5.3 = 12.3 ns).
  EXPECT_NEAR(r.step_busy_ns[0], 12.4, 1e-9);
  const CostReport c = price(r, p, a.chips, tiles_in_use(a), 1);
  EXPECT_EQ(c.tiles, 2);
  EXPECT_NEAR(c.dynamic_j.hops_east_west, 3 * 3.0e-12, 1e-18);
  EXPECT_NEAR(c.barrier_time_s, 3 * (113.0 + 352.0 / 31.0) * 1e-9, 1e-15);
}

TEST(Energy, MergeTakesTheBusiestStep) {
  ActivityRecord a, b;
  a.counts.steps = 2;
  a.counts.synaptic_ops = 5;
  a.step_busy_ns = {10, 1};
  b.counts.steps = 2;
  b.counts.synaptic_ops = 7;
  b.step_busy_ns = {3, 4};
  const ActivityRecord m = merge(std::vector<ActivityRecord>{a, b});
  EXPECT_EQ(m.counts.steps, 2u);
  EXPECT_EQ(m.counts.synaptic_ops, 12u);
  EXPECT_EQ(m.step_busy_ns, (std::vector<double>{10, 4}));
}

namespace {

// A small expert on Loihi 2 in both fixed-point forms: the counter's synaptic operations must
// equal the engine's own delivered events over the same window (every synapse a spike reaches is
// one operation), and every compartment is updated once per step, or once per substep for a
// conductance program.
void expect_counts_match_engine_events(Backend backend, std::uint64_t updates_per_step) {
  std::vector<std::vector<float>> prototypes(3, std::vector<float>(36));
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 36; ++i) prototypes[k][i] = float((i * 7 + k * 11) % 36) / 35.f;
  SyntheticExpertOptions o;
  o.excitatory = 12;
  o.weight_sum = 8.0;
  ExpertNetwork e = synthetic_expert(test_support::hw_expert_shape(), prototypes, o);
  const ResourceProfile p = builtin_profile("loihi2");
  const ExpertForms forms = expert_forms(test_support::named_expert(e), p);
  const NetworkGraph g = expert_graph(forms.current.spec, e.name, 8);
  const Allocation a = allocate(std::span<const NetworkGraph>(&g, 1), p);

  const std::vector<std::vector<float>> rates{std::vector<float>(36, 60.f)};
  const PresentationSchedule schedule{0, 200, 100};
  const double dt = forms.dt_ms(Backend::FloatCurrent);
  const auto spikes = poisson_presentations(rates, schedule, dt, 3);
  NetworkSpec spec = forms.spec(backend);
  spec.partition = {.dt_ms = dt};
  spec.population("input").model = ModelSpec::of<models::SpikeListSource>({spikes});
  Partition partition(spec);
  auto& exc_spikes = partition.monitor_spike_counts(partition.population("exc"));
  OperationCounter counter(partition, g, a, 0, p);
  for (Step s = 0; s < partition.time().steps(300); ++s) {
    partition.step();
    counter.record();
  }
  const OperationCounts& n = counter.activity().counts;
  EXPECT_GT(exc_spikes.total(), 0u);
  EXPECT_EQ(n.synaptic_ops, partition.synaptic_events());
  EXPECT_EQ(n.input_spikes, spikes.size());
  EXPECT_EQ(n.neuron_updates_active + n.neuron_updates_inactive, 24u * n.steps * updates_per_step);
}

}  // namespace

TEST(Energy, ExpertCountsMatchTheEngineEvents) { expect_counts_match_engine_events(Backend::FixedCurrent, 1); }

TEST(Energy, ConductanceProgramCountsOneUpdatePerSubstep) {
  expect_counts_match_engine_events(Backend::FixedConductance, 2);  // 0.2 ms hardware step, 0.1 ms substeps
}
