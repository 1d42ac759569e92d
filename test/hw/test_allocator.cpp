// Synapse memory, core splits and placements against allocations worked out by hand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numeric>

#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/placement.hpp"
#include "neuroshard/hw/synapse_memory.hpp"

#include "../support/hw_forms.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

const SynapseFormat k8bit{8, false, false, false};
const SynapseFormat k8bitDelayed{8, false, true, false};

std::vector<Index> range(Index first, Index last) {
  std::vector<Index> v(last - first);
  std::iota(v.begin(), v.end(), first);
  return v;
}

Allocation allocate_one(const NetworkGraph& g, const ResourceProfile& p, AllocationOptions o = {}) {
  return allocate(std::span<const NetworkGraph>(&g, 1), p, o);
}

const PopulationSplit& split_of(const Allocation& a, const std::string& name) {
  for (const auto& s : a.partitions.at(0).populations)
    if (s.population == name) return s;
  throw std::runtime_error("no population " + name);
}

}  // namespace

TEST(SynapseMemory, BlocksHeadersAndWords) {
  const SynapseEncoding e = builtin_profile("loihi1").synapses;
  // 64 consecutive 8-bit synapses: 10 + 512 = 522 bits -> 9 words = 576 bits (9 bits per synapse).
  AxonStorage s = axon_storage(range(0, 64), k8bit, e);
  EXPECT_EQ(s.bits, 576);
  EXPECT_EQ(s.blocks, 1);
  EXPECT_FALSE(s.sparse);
  // 65: a second block of one synapse, 10 + 8 -> one word.
  EXPECT_EQ(axon_storage(range(0, 65), k8bit, e).bits, 640);
  // 400 targets with 8-bit weights and 6-bit delays: 6 x (10 + 64 x 14 = 906 -> 960) + (10 + 16 x 14 = 234 -> 256).
  s = axon_storage(range(0, 400), k8bitDelayed, e);
  EXPECT_EQ(s.bits, 6016);
  EXPECT_EQ(s.blocks, 7);
  // Scattered targets: three dense runs cost 3 x 64; one sparse block 10 + 3 x (8 + 10) = 64.
  s = axon_storage(std::vector<Index>{0, 2, 4}, k8bit, e);
  EXPECT_EQ(s.bits, 64);
  EXPECT_TRUE(s.sparse);
  EXPECT_EQ(synapse_bits({8, true, true, true}, e), 8 + 1 + 6 + 8);
}

TEST(Allocator, SynapseMemoryForcesASplit) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.synapse_memory_bits = 6400;
  NetworkGraph g{"dense"};
  const auto in = g.add_population({"input", 100, true});
  const auto a = g.add_population({"a", 10});
  g.add_dense("in -> a", in, a, k8bit);
  const Allocation alloc = allocate_one(g, p);
  // One core: 100 axons x (10 + 10 x 8 = 90 -> 128) = 12800 bits. Two cores of 5: 100 x 64 = 6400.
  const auto& s = split_of(alloc, "a");
  ASSERT_EQ(s.cores.size(), 2u);
  EXPECT_EQ(s.limit, "synapse_memory_bits");
  EXPECT_NE(s.detail.find("with 1 core a core would need 12800 synapse_memory_bits (limit 6400)"), std::string::npos)
      << s.detail;
  for (std::size_t c : s.cores) {
    const CoreUsage& u = alloc.cores[c].usage;
    EXPECT_EQ(u.compartments, 5);
    EXPECT_EQ(u.input_axons, 100);
    EXPECT_EQ(u.synapses, 500);
    EXPECT_EQ(u.synapse_bits, 6400);
    EXPECT_EQ(u.synapse_blocks, 100);
  }
  EXPECT_TRUE(split_of(alloc, "input").cores.empty());
  EXPECT_EQ(alloc.total().synapse_bits, 12800);
}

TEST(Allocator, CompartmentsAndInputAxonsForceSplits) {
  const ResourceProfile p = builtin_profile("loihi1");
  NetworkGraph g{"big"};
  g.add_population({"cells", 2500});
  const Allocation a = allocate_one(g, p);
  const auto& s = split_of(a, "cells");
  ASSERT_EQ(s.cores.size(), 3u);  // 834 + 833 + 833
  EXPECT_EQ(a.cores[s.cores[0]].usage.compartments, 834);
  EXPECT_EQ(a.cores[s.cores[2]].usage.compartments, 833);
  EXPECT_EQ(s.limit, "compartments");

  ResourceProfile narrow = p;
  narrow.core.input_axons = 30;
  NetworkGraph h{"relay"};
  const auto in = h.add_population({"input", 100, true});
  const auto b = h.add_population({"b", 100});
  h.add_one_to_one("in -> b", in, b, k8bit);
  const Allocation r = allocate_one(h, narrow);
  const auto& t = split_of(r, "b");
  ASSERT_EQ(t.cores.size(), 4u);  // 3 cores would need 34 axons each
  EXPECT_EQ(t.limit, "input_axons");
  EXPECT_NE(t.detail.find("with 3 cores a core would need 34 input_axons (limit 30)"), std::string::npos) << t.detail;
  EXPECT_EQ(r.cores[t.cores[0]].usage.input_axons, 25);
}

// The message of the ParameterError that allocating `g` raises.
std::string allocation_error(const NetworkGraph& g, const ResourceProfile& p) {
  try {
    allocate_one(g, p);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Allocator, AFanInNoSplitLowersFailsAtOnceNamingTheResource) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.input_axons = 40;
  NetworkGraph g{"wide"};
  const auto in = g.add_population({"input", 30, true});
  const auto exc = g.add_population({"exc", 20});
  const auto inh = g.add_population({"inh", 20});
  g.add_dense("in -> exc", in, exc, k8bit);
  g.add_all_but_self("inh -> exc", inh, exc, k8bit);
  // Every part of exc receives every input and every inhibitory neuron: 30 + 20 axons on any
  // core, and a neuron alone still 30 + 19.
  const std::string message = allocation_error(g, p);
  EXPECT_NE(message.find("population 'exc' fits no core of profile 'loihi1' however it is split: input_axons: needs 49 "
                         "even with one neuron per core, limit 40 per core"), std::string::npos) << message;
  EXPECT_NE(message.find("does not lower its fan-in"), std::string::npos) << message;
}

TEST(Allocator, OutputAxonsNoSplitFixesAreNamed) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.compartments = 25;
  p.core.output_axons = 3;
  NetworkGraph g{"fan-out"};
  const auto sender = g.add_population({"p", 2});
  const auto receiver = g.add_population({"q", 100});
  g.add_dense("p -> q", sender, receiver, k8bit);
  // q takes 4 cores, so every p neuron has 4 output axons, even alone on its core.
  const std::string message = allocation_error(g, p);
  EXPECT_NE(message.find("population 'p' does not fit even one neuron per core of profile 'loihi1': with 2 cores a "
                         "core would need 4 output_axons (limit 3)"), std::string::npos) << message;
}

TEST(Allocator, OutputAxonsSplitTheSender) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.compartments = 25;
  p.core.output_axons = 10;
  NetworkGraph g{"fan-out"};
  const auto sender = g.add_population({"p", 4});
  const auto receiver = g.add_population({"q", 100});
  g.add_dense("p -> q", sender, receiver, k8bit);
  const Allocation a = allocate_one(g, p);
  // q needs 4 cores (25 compartments each); every p neuron then has 4 output axons: 16 > 10 on
  // one core, 8 on each of two.
  EXPECT_EQ(split_of(a, "q").cores.size(), 4u);
  const auto& s = split_of(a, "p");
  ASSERT_EQ(s.cores.size(), 2u);
  EXPECT_EQ(s.limit, "output_axons");
  EXPECT_EQ(a.cores[s.cores[0]].usage.output_axons, 8);
  EXPECT_EQ(a.cores[split_of(a, "q").cores[0]].usage.input_axons, 4);
}

TEST(Allocator, ThresholdConfigurationsSplitOnlyWhenAsked) {
  const ResourceProfile p = [] {
    auto q = builtin_profile("loihi1");
    q.core.threshold_configurations = 4;
    return q;
  }();
  NetworkGraph g{"thresholds"};
  g.add_population({"n", 10, false, {9, 8, 7, 6, 5, 4, 3, 2, 1, 0}});
  const Allocation clustered = allocate_one(g, p);
  EXPECT_EQ(split_of(clustered, "n").cores.size(), 1u);
  const Allocation split = allocate_one(g, p, {.thresholds = ThresholdPolicy::SplitCores});
  const auto& s = split_of(split, "n");
  ASSERT_EQ(s.cores.size(), 3u);  // 4 + 3 + 3 neurons grouped by threshold; 2 cores would hold 5 each
  EXPECT_EQ(s.limit, "threshold_configurations");
  EXPECT_EQ(split.cores[s.cores[0]].neurons, (std::vector<Index>{9, 8, 7, 6}));
  EXPECT_EQ(split.cores[s.cores[0]].usage.threshold_configurations, 4);
  EXPECT_EQ(split.partitions[0].core_of[0][0], std::int32_t(s.cores[2]));
}

TEST(Allocator, OneExpertOnLoihi1AndLoihi2) {
  // The expert's structure: 784 inputs -> 400 dense (8-bit weights, 6-bit delays), one-to-one
  // to 400 inhibitory, all-but-self back. Worked out per core (docs/hardware.md): 6 excitatory
  // cores would need 1,057,408 bits > 1,048,576; 7 need at most 858,880.
  test_support::CurrentParts c;
  c.dt_ms = 0.2;
  c.input_weights = Eigen::MatrixXf::Constant(784, 400, 0.1f);
  c.input_delay_steps = IntMatrix::Constant(784, 400, 7);
  const NetworkGraph g = expert_graph(test_support::current_spec(c), "expert", 8);
  const Allocation one = allocate_one(g, builtin_profile("loihi1"));
  const auto& exc = split_of(one, "exc");
  ASSERT_EQ(exc.cores.size(), 7u);
  EXPECT_EQ(exc.limit, "synapse_memory_bits");
  EXPECT_NE(exc.detail.find("1057408"), std::string::npos) << exc.detail;
  std::int64_t worst = 0;
  for (std::size_t k : exc.cores) {
    worst = std::max(worst, one.cores[k].usage.synapse_bits);
    EXPECT_EQ(one.cores[k].usage.input_axons, 784 + 400);
  }
  EXPECT_EQ(worst, 858880);
  const auto& inh = split_of(one, "inh");
  ASSERT_EQ(inh.cores.size(), 1u);
  EXPECT_EQ(one.cores[inh.cores[0]].usage.output_axons, 400 * 7);
  EXPECT_EQ(one.cores[inh.cores[0]].usage.synapse_bits, 400 * 64);
  EXPECT_EQ(one.partitions[0].core_count(), 8u);
  EXPECT_EQ(one.chips, 1);
  EXPECT_EQ(one.total().synapses, 784 * 400 + 400 + 400 * 399);

  const Allocation two = allocate_one(g, builtin_profile("loihi2"));
  EXPECT_EQ(split_of(two, "exc").cores.size(), 4u);  // 1,565,440 <= 1,572,864 bits
  EXPECT_EQ(split_of(two, "inh").cores.size(), 1u);
}

TEST(Placement, MeshCoordinatesAndRoutes) {
  const ChipLayout l = builtin_profile("loihi1").chip;  // 4 cores per tile, 8 x 4 tiles, 8 chips per row
  EXPECT_EQ(location_of_slot(0, 4, l, false).tile_x, 1);
  const CoreLocation raster = location_of_slot(0, 35, l, false);   // tile 8: row 1, column 0
  const CoreLocation snake = location_of_slot(0, 35, l, true);     // odd rows run backwards: column 7
  EXPECT_EQ(raster.tile_x, 0);
  EXPECT_EQ(raster.tile_y, 1);
  EXPECT_EQ(snake.tile_x, 7);
  const MeshRoute r = route(location_of_slot(0, 0, l, false), raster);
  EXPECT_FALSE(r.same_tile);
  EXPECT_EQ(r.east_west, 0);
  EXPECT_EQ(r.north_south, 1);
  const MeshRoute c = route(location_of_slot(0, 0, l, false), location_of_slot(1, 0, l, false));
  EXPECT_EQ(c.east_west, 8);
  EXPECT_EQ(c.chip_crossings, 1);
  EXPECT_TRUE(route(location_of_slot(0, 1, l, false), host_location()).same_tile);
}

TEST(Placement, TrafficAwareKeepsPartitionsOnOneChip) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.compartments = 10;
  p.chip.cores_per_chip = 4;
  p.chip.cores_per_tile = 2;
  p.chip.tiles_x = 2;
  p.chip.tiles_y = 1;
  std::vector<NetworkGraph> graphs;
  for (const char* name : {"first", "second"}) {
    NetworkGraph g{name};
    const auto x = g.add_population({"x", 30});  // 3 cores
    g.add_all_but_self("x -> x", x, x, k8bit);
    graphs.push_back(std::move(g));
  }
  const Allocation greedy = allocate(graphs, p, {.placement = PlacementStrategy::Greedy});
  EXPECT_EQ(greedy.chips, 2);
  EXPECT_EQ(greedy.partitions[0].chips, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(greedy.partitions[1].chips, (std::vector<std::int64_t>{0, 1}));  // split across the boundary
  const Allocation aware = allocate(graphs, p, {.placement = PlacementStrategy::TrafficAware});
  EXPECT_EQ(aware.chips, 2);
  EXPECT_EQ(aware.partitions[0].chips.size(), 1u);
  EXPECT_EQ(aware.partitions[1].chips.size(), 1u);
  EXPECT_NE(aware.partitions[0].chips, aware.partitions[1].chips);
  // Traffic: every core of a partition sends to all three of its cores (all-but-self).
  const auto t = core_traffic(graphs, aware);
  EXPECT_EQ(t[0][1], 10);
  EXPECT_EQ(t[0][0], 10);
  EXPECT_EQ(t[0][3], 0);
}

TEST(Allocator, ReportsAsJsonAndTable) {
  ResourceProfile p = builtin_profile("loihi1");
  p.core.synapse_memory_bits = 6400;
  NetworkGraph g{"dense"};
  const auto in = g.add_population({"input", 100, true});
  const auto a = g.add_population({"a", 10});
  g.add_dense("in -> a", in, a, k8bit);
  const Allocation alloc = allocate_one(g, p);
  const auto j = alloc.to_json();
  EXPECT_EQ(j["total"]["cores"], 2);
  EXPECT_EQ(j["partitions"][0]["populations"][1]["split_limit"], "synapse_memory_bits");
  EXPECT_DOUBLE_EQ(j["total"]["utilisation"]["synapse_memory"].get<double>(), 1.0);
  EXPECT_NE(alloc.to_table().find("synapse_memory_bits"), std::string::npos);
}
