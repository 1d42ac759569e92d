#pragma once
// What the allocator and the operation counter need to know of a partition: its populations
// (sizes, which are external inputs, which threshold each neuron uses) and its synapse groups
// (who connects to whom, in what synapse format). No weights, no dynamics.
#include <cstdint>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/core/spike_history.hpp"

namespace neuroshard::hw {


struct GraphPopulation {
  std::string name;
  std::size_t size = 0;
  bool external = false;                      // spikes come from the host: no compartments
  std::vector<std::int32_t> threshold_ids{};  // one per neuron (empty: all share one threshold)
};

// The synapse format decides the stored bits per synapse. Every group has its own weight
// exponent, so every group takes one synapse configuration of each core it reaches.
struct SynapseFormat {
  int weight_bits = 8;
  bool mixed_sign = false;  // one more bit for the sign
  bool delays = false;      // a delay field per synapse
  bool plastic = false;     // a learning tag per synapse
};

// Compressed rows: the targets of source s are targets[row_offsets[s] .. row_offsets[s + 1]), sorted.
struct GraphGroup {
  std::string name;
  std::size_t source = 0, target = 0;  // population indices
  std::vector<std::uint32_t> row_offsets;
  std::vector<Index> targets;
  SynapseFormat format;

  std::size_t synapse_count() const { return targets.size(); }
};

struct NetworkGraph {
  std::string name;
  std::vector<GraphPopulation> populations{};
  std::vector<GraphGroup> groups{};

  std::size_t add_population(GraphPopulation population);
  std::size_t population_index(const std::string& name) const;  // throws ParameterError naming the known ones
  // Connectivity patterns; each returns the group's index.
  std::size_t add_dense(std::string name, std::size_t source, std::size_t target, SynapseFormat format);
  std::size_t add_one_to_one(std::string name, std::size_t source, std::size_t target, SynapseFormat format);
  std::size_t add_all_but_self(std::string name, std::size_t source, std::size_t target, SynapseFormat format);
  std::size_t add_group(GraphGroup group);  // validates sizes and ordering
};

// The graph of one expert from its float-current form (map_to_current(...).spec): its populations
// (sources external), "input" -> "exc" dense, "exc" -> "inh" one to one, "inh" -> "exc" all but
// self; the threshold ids are those of "exc".
NetworkGraph expert_graph(const NetworkSpec& mapped, std::string name, int weight_bits,
                          std::vector<std::int32_t> excitatory_threshold_ids = {});

}  // namespace neuroshard::hw
