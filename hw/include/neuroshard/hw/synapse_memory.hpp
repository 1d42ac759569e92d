#pragma once
// Synapse memory accounting. The synapses one input axon has on one core are stored in blocks
// of at most block_max_synapses synapses, each block a header plus its synapses, rounded up to
// whole words. A dense block covers a run of consecutive targets (the header holds the first);
// a sparse block stores each synapse's target index. The cheaper layout is used.
#include <cstdint>
#include <span>

#include "neuroshard/core/spike_history.hpp"
#include "neuroshard/hw/network_graph.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

// Bits of one synapse (weight, sign, delay, learning tag), without a target index.
std::int64_t synapse_bits(const SynapseFormat& format, const SynapseEncoding& encoding);

struct AxonStorage {
  std::int64_t bits = 0;
  std::int64_t blocks = 0;
  bool sparse = false;
};

// Storage of one axon's synapses on one core; `local_targets` are the targets' indices on that
// core, sorted ascending and distinct.
AxonStorage axon_storage(std::span<const Index> local_targets, const SynapseFormat& format, const SynapseEncoding& encoding);

}  // namespace neuroshard::hw
