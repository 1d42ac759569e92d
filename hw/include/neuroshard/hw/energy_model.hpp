#pragma once
// Prices counted operations with a profile's per-operation energies and times.
//   dynamic energy = sum over operation kinds of count x energy
//   step time      = busiest core's time (its synaptic ops, neuron updates and outgoing spike
//                    messages, serialised) + the barrier for the tiles in use
//   latency        = sum of the step times
//   static energy  = static power per chip x chips x latency (the chips' time, not simulated time)
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/operation_counter.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

struct EnergyBreakdown {
  double synaptic_ops = 0, synaptic_updates = 0, neuron_updates_active = 0, neuron_updates_inactive = 0;
  double spikes_in_tile = 0, hops_east_west = 0, hops_north_south = 0, chip_crossings = 0;
  double total() const;
};

struct CostReport {
  std::string profile;
  std::size_t queries = 0;
  std::int64_t chips = 0, tiles = 0;
  OperationCounts counts;
  EnergyBreakdown dynamic_j;
  double compute_time_s = 0, barrier_time_s = 0;
  double static_power_w = 0;   // of all chips

  double latency_s() const { return compute_time_s + barrier_time_s; }
  double dynamic_energy_j() const { return dynamic_j.total(); }
  double static_energy_j() const { return static_power_w * latency_s(); }
  double total_energy_j() const { return dynamic_energy_j() + static_energy_j(); }
  double per_query(double value) const { return queries ? value / double(queries) : 0.0; }
  double per_step(double value) const { return counts.steps ? value / double(counts.steps) : 0.0; }

  nlohmann::json to_json() const;
  std::string to_table() const;
};

// Tiles holding at least one allocated core.
std::int64_t tiles_in_use(const Allocation& allocation);

CostReport price(const ActivityRecord& activity, const ResourceProfile& profile, std::int64_t chips, std::int64_t tiles,
                 std::size_t queries);

}  // namespace neuroshard::hw
