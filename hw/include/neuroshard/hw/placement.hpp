#pragma once
// Placing cores on chips and routing spikes between them. Spikes travel the mesh of tiles: a
// message between cores of one tile is a spike within the tile; otherwise it makes one hop per
// tile east-west and north-south, and every chip boundary it crosses is a chip crossing.
// Input spikes from the host enter at tile (0, 0) of chip 0.
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/network_graph.hpp"

namespace neuroshard::hw {

struct MeshRoute {
  bool same_tile = false;
  std::int64_t east_west = 0, north_south = 0, chip_crossings = 0;
};

MeshRoute route(const CoreLocation& from, const CoreLocation& to);
CoreLocation host_location();
CoreLocation location_of_slot(std::int64_t chip, std::int64_t slot, const ChipLayout& layout, bool serpentine);

// Spike routes between cores: traffic[a][b] = number of neurons of core a with synapses on core b.
std::vector<std::vector<std::int64_t>> core_traffic(std::span<const NetworkGraph> graphs, const Allocation& allocation);

// Sets every core's location (and allocation.chips, each partition's chips).
void place(Allocation& allocation, std::span<const NetworkGraph> graphs, PlacementStrategy strategy);

}  // namespace neuroshard::hw
