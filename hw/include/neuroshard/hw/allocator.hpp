#pragma once
// The core allocator. Every population of every partition (expert) gets its own cores: the
// smallest number of equal parts for which each part fits one core's compartments, input axons,
// output axons, synapse memory and (with ThresholdPolicy::SplitCores) threshold configurations.
// Where a core's threshold configurations are limited, a population's neurons are ordered by
// threshold before they are cut into parts, so that each core holds a narrow range of them.
// The cores are then placed on the chips' meshes (placement.hpp). The allocation records which
// limit forced each split.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/hw/network_graph.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

enum class PlacementStrategy {
  Greedy,        // cores in order, filling one chip after the other
  TrafficAware,  // partitions kept on one chip where they fit; communicating cores side by side
};

struct AllocationOptions {
  ThresholdPolicy thresholds = ThresholdPolicy::Cluster;
  PlacementStrategy placement = PlacementStrategy::Greedy;
};

struct CoreUsage {
  std::int64_t compartments = 0, input_axons = 0, output_axons = 0;
  std::int64_t synapse_bits = 0, synapses = 0, synapse_blocks = 0;
  std::int64_t threshold_configurations = 0, synapse_configurations = 0;
  CoreUsage& operator+=(const CoreUsage& other);
};

// Where a core sits: its chip, its slot on the chip, and its tile in the system's global mesh
// (chips laid out in rows of chips_per_row, each a tiles_x x tiles_y mesh of tiles).
struct CoreLocation {
  std::int64_t chip = 0, slot = 0;
  std::int64_t tile_x = 0, tile_y = 0;   // global tile coordinates
  std::int64_t chip_x = 0, chip_y = 0;   // the chip's position in the system
};

struct Core {
  std::size_t partition = 0, population = 0, part = 0;
  std::vector<Index> neurons;  // the population's neurons held by this core, in core order
  CoreUsage usage;
  CoreLocation location;
};

struct PopulationSplit {
  std::string population;
  std::size_t size = 0;
  bool external = false;
  std::vector<std::size_t> cores;  // global core indices
  std::string limit = "none";      // the resource(s) one core fewer would exceed
  std::string detail;
};

struct PartitionAllocation {
  std::string name;
  std::vector<PopulationSplit> populations;        // in graph order
  std::vector<std::vector<std::int32_t>> core_of;  // per population, per neuron: global core, -1 if external
  std::vector<std::int64_t> chips;                 // chips this partition uses
  CoreUsage used;
  std::size_t core_count() const;
};

struct Allocation {
  CoreLimits limits;
  ChipLayout layout;
  PlacementStrategy placement = PlacementStrategy::Greedy;
  std::vector<Core> cores;
  std::vector<PartitionAllocation> partitions;
  std::int64_t chips = 0;

  CoreUsage total() const;
  nlohmann::json to_json() const;
  std::string to_table() const;
};

Allocation allocate(std::span<const NetworkGraph> partitions, const ResourceProfile& profile,
                    const AllocationOptions& options = {});

}  // namespace neuroshard::hw
