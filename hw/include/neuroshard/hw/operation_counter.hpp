#pragma once
// Counts, step by step, the operations a partition would cost on its allocated cores: synaptic
// operations (one per synapse a spike reaches, on the core that holds it, in the step the
// spike arrives), neuron updates (every compartment every step; active when it had input or
// non-zero state), spike messages (one per destination core: within a tile, or hops and chip
// crossings), and one barrier per step. It also keeps the busiest core's time of every step,
// from which the latency follows.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/partition.hpp"
#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/network_graph.hpp"
#include "neuroshard/hw/placement.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

struct OperationCounts {
  std::uint64_t steps = 0;
  std::uint64_t synaptic_ops = 0, synaptic_updates = 0;
  std::uint64_t neuron_updates_active = 0, neuron_updates_inactive = 0;
  std::uint64_t spikes = 0, input_spikes = 0;
  std::uint64_t messages = 0, messages_in_tile = 0;
  std::uint64_t hops_east_west = 0, hops_north_south = 0, chip_crossings = 0;

  OperationCounts& operator+=(const OperationCounts& other);
  nlohmann::json to_json() const;
};

// The operations of a window (a query, a run) and, per step, the busiest core's time in ns.
struct ActivityRecord {
  OperationCounts counts;
  std::vector<double> step_busy_ns;
};

// Partitions run side by side: counts add up, each step lasts as long as its busiest core anywhere.
ActivityRecord merge(std::span<const ActivityRecord> records);

class OperationCounter {
 public:
  // The partition's populations must carry the graph's population names; external populations
  // are spike sources on the host. `index` is the partition's position in the allocation.
  OperationCounter(const Partition& partition, const NetworkGraph& graph, const Allocation& allocation,
                   std::size_t index, const ResourceProfile& profile);

  // Call after every Partition::step().
  void record();
  // Starts a new window.
  void restart();
  const ActivityRecord& activity() const { return record_; }

 private:
  struct Route {
    std::uint32_t core;  // destination, local index
    std::uint32_t synapses;
    MeshRoute mesh;
    double message_ns;
  };
  struct Source {
    const PopulationBase* population;
    bool external;
    std::vector<std::uint32_t> route_offsets;  // per neuron into routes
    std::vector<Route> routes;
    std::vector<std::int32_t> core_of;         // local core per neuron, -1 if external
    const AlignedVector<std::uint8_t>* active = nullptr;  // fixed compartments' activity flags, or null
    std::uint32_t updates_per_step = 1;                    // neuron updates per compartment and step
  };

  std::vector<Source> sources_;
  std::size_t cores_ = 0;
  OperationCost synaptic_op_, active_, inactive_;
  std::vector<std::uint64_t> step_synops_, step_active_, step_inactive_;
  std::vector<double> step_message_ns_;  // per local core, plus the host's lane at the end
  ActivityRecord record_;
};

}  // namespace neuroshard::hw
