#include "neuroshard/hw/energy_model.hpp"

#include <nlohmann/json.hpp>
#include <set>

namespace neuroshard::hw {

double EnergyBreakdown::total() const {
  return synaptic_ops + synaptic_updates + neuron_updates_active + neuron_updates_inactive + spikes_in_tile +
         hops_east_west + hops_north_south + chip_crossings;
}

std::int64_t tiles_in_use(const Allocation& a) {
  std::set<std::pair<std::int64_t, std::int64_t>> tiles;
  for (const auto& c : a.cores) tiles.emplace(c.location.tile_x, c.location.tile_y);
  return std::int64_t(tiles.size());
}

CostReport price(const ActivityRecord& activity, const ResourceProfile& profile, std::int64_t chips, std::int64_t tiles,
                 std::size_t queries) {
  constexpr double pj = 1e-12, ns = 1e-9;
  const auto& k = profile.costs;
  const OperationCounts& n = activity.counts;
  CostReport r;
  r.profile = profile.name;
  r.queries = queries;
  r.chips = chips;
  r.tiles = tiles;
  r.counts = n;
  r.dynamic_j.synaptic_ops = double(n.synaptic_ops) * k.synaptic_op.energy_pj * pj;
  r.dynamic_j.synaptic_updates = double(n.synaptic_updates) * k.synaptic_update.energy_pj * pj;
  r.dynamic_j.neuron_updates_active = double(n.neuron_updates_active) * k.neuron_update_active.energy_pj * pj;
  r.dynamic_j.neuron_updates_inactive = double(n.neuron_updates_inactive) * k.neuron_update_inactive.energy_pj * pj;
  r.dynamic_j.spikes_in_tile = double(n.messages_in_tile) * k.spike_in_tile.energy_pj * pj;
  r.dynamic_j.hops_east_west = double(n.hops_east_west) * k.hop_east_west.energy_pj * pj;
  r.dynamic_j.hops_north_south = double(n.hops_north_south) * k.hop_north_south.energy_pj * pj;
  r.dynamic_j.chip_crossings = double(n.chip_crossings) * k.chip_crossing.energy_pj * pj;
  for (double busy : activity.step_busy_ns) r.compute_time_s += busy * ns;
  r.barrier_time_s = double(n.steps) * profile.barrier_ns(tiles) * ns;
  r.static_power_w = profile.chip.static_power_w * double(chips);
  return r;
}

nlohmann::json CostReport::to_json() const {
  const auto values = [&](auto f) {
    return nlohmann::json{{"dynamic_energy_j", f(dynamic_energy_j())},
                          {"static_energy_j", f(static_energy_j())},
                          {"total_energy_j", f(total_energy_j())},
                          {"latency_s", f(latency_s())}};
  };
  return {{"profile", profile},
          {"queries", queries},
          {"chips", chips},
          {"tiles", tiles},
          {"counts", counts.to_json()},
          {"dynamic_energy_breakdown_j",
           {{"synaptic_ops", dynamic_j.synaptic_ops},
            {"synaptic_updates", dynamic_j.synaptic_updates},
            {"neuron_updates_active", dynamic_j.neuron_updates_active},
            {"neuron_updates_inactive", dynamic_j.neuron_updates_inactive},
            {"spikes_in_tile", dynamic_j.spikes_in_tile},
            {"hops_east_west", dynamic_j.hops_east_west},
            {"hops_north_south", dynamic_j.hops_north_south},
            {"chip_crossings", dynamic_j.chip_crossings}}},
          {"compute_time_s", compute_time_s},
          {"barrier_time_s", barrier_time_s},
          {"static_power_w", static_power_w},
          {"static_energy_over", "the chips' run time (latency), not the simulated time"},
          {"total", values([](double v) { return v; })},
          {"per_query", values([&](double v) { return per_query(v); })},
          {"per_step", values([&](double v) { return per_step(v); })}};
}

std::string CostReport::to_table() const {
  std::string out = fmt::format("energy and time on {} ({} chip{}, {} tiles, {} quer{}, {} steps)\n", profile, chips,
                                chips == 1 ? "" : "s", tiles, queries, queries == 1 ? "y" : "ies", counts.steps);
  out += fmt::format("{:<28} {:>14} {:>14} {:>14}\n", "", "total", "per query", "per step");
  const auto row = [&](const char* name, double value, const char* unit, double scale) {
    out += fmt::format("{:<28} {:>11.4g} {:<2} {:>11.4g} {:<2} {:>11.4g} {:<2}\n", name, value * scale, unit,
                       per_query(value) * scale, unit, per_step(value) * scale, unit);
  };
  row("dynamic energy", dynamic_energy_j(), "uJ", 1e6);
  row("  synaptic operations", dynamic_j.synaptic_ops, "uJ", 1e6);
  row("  neuron updates", dynamic_j.neuron_updates_active + dynamic_j.neuron_updates_inactive, "uJ", 1e6);
  row("  spike messages", dynamic_j.spikes_in_tile + dynamic_j.hops_east_west + dynamic_j.hops_north_south +
                              dynamic_j.chip_crossings, "uJ", 1e6);
  row("static energy", static_energy_j(), "uJ", 1e6);
  row("energy with static power", total_energy_j(), "uJ", 1e6);
  row("latency", latency_s(), "ms", 1e3);
  row("  of which barriers", barrier_time_s, "ms", 1e3);
  out += fmt::format("{:<28} {:>14} {:>14} {:>14.4g}\n", "synaptic operations", counts.synaptic_ops,
                     queries ? counts.synaptic_ops / queries : 0, per_step(double(counts.synaptic_ops)));
  out += fmt::format("{:<28} {:>14} {:>14} {:>14.4g}\n", "spikes (compartments)", counts.spikes,
                     queries ? counts.spikes / queries : 0, per_step(double(counts.spikes)));
  return out;
}

}  // namespace neuroshard::hw
