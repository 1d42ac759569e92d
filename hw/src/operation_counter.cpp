#include "neuroshard/hw/operation_counter.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "neuroshard/core/population.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_conductance_compartment.hpp"

namespace neuroshard::hw {

OperationCounts& OperationCounts::operator+=(const OperationCounts& o) {
  steps = std::max(steps, o.steps);  // partitions run the same steps side by side
  synaptic_ops += o.synaptic_ops;
  synaptic_updates += o.synaptic_updates;
  neuron_updates_active += o.neuron_updates_active;
  neuron_updates_inactive += o.neuron_updates_inactive;
  spikes += o.spikes;
  input_spikes += o.input_spikes;
  messages += o.messages;
  messages_in_tile += o.messages_in_tile;
  hops_east_west += o.hops_east_west;
  hops_north_south += o.hops_north_south;
  chip_crossings += o.chip_crossings;
  return *this;
}

nlohmann::json OperationCounts::to_json() const {
  return {{"steps", steps},
          {"synaptic_ops", synaptic_ops},
          {"synaptic_updates", synaptic_updates},
          {"neuron_updates_active", neuron_updates_active},
          {"neuron_updates_inactive", neuron_updates_inactive},
          {"spikes", spikes},
          {"input_spikes", input_spikes},
          {"messages", messages},
          {"messages_in_tile", messages_in_tile},
          {"hops_east_west", hops_east_west},
          {"hops_north_south", hops_north_south},
          {"chip_crossings", chip_crossings},
          {"barriers", steps}};
}

ActivityRecord merge(std::span<const ActivityRecord> records) {
  ActivityRecord out;
  for (const auto& r : records) {
    out.counts += r.counts;
    if (out.step_busy_ns.size() < r.step_busy_ns.size()) out.step_busy_ns.resize(r.step_busy_ns.size(), 0.0);
    for (std::size_t t = 0; t < r.step_busy_ns.size(); ++t)
      out.step_busy_ns[t] = std::max(out.step_busy_ns[t], r.step_busy_ns[t]);
  }
  return out;
}

OperationCounter::OperationCounter(const Partition& partition, const NetworkGraph& graph, const Allocation& allocation,
                                   std::size_t index, const ResourceProfile& profile)
    : synaptic_op_(profile.costs.synaptic_op),
      active_(profile.costs.neuron_update_active),
      inactive_(profile.costs.neuron_update_inactive) {
  if (index >= allocation.partitions.size())
    fail_parameter("operation counter: partition index {} out of range, the allocation has {}", index,
                   allocation.partitions.size());
  const auto& pa = allocation.partitions[index];
  // Local numbering of this partition's cores.
  std::map<std::int32_t, std::uint32_t> local;
  std::vector<CoreLocation> where;
  for (const auto& split : pa.populations)
    for (std::size_t c : split.cores) {
      local.emplace(std::int32_t(c), std::uint32_t(where.size()));
      where.push_back(allocation.cores[c].location);
    }
  cores_ = where.size();
  const auto& costs = profile.costs;
  const auto message_ns = [&](const MeshRoute& m) {
    return m.same_tile ? costs.spike_in_tile.time_ns
                       : m.east_west * costs.hop_east_west.time_ns + m.north_south * costs.hop_north_south.time_ns +
                             m.chip_crossings * costs.chip_crossing.time_ns;
  };

  for (std::size_t p = 0; p < graph.populations.size(); ++p) {
    const auto& gp = graph.populations[p];
    Source s;
    s.population = &partition.population(gp.name);
    if (s.population->size() != gp.size)
      fail_parameter("operation counter: population '{}' has {} neurons, the graph says {}", gp.name,
                     s.population->size(), gp.size);
    s.external = gp.external;
    s.core_of.assign(gp.size, -1);
    for (std::size_t i = 0; i < gp.size; ++i)
      if (pa.core_of[p][i] >= 0) s.core_of[i] = std::int32_t(local.at(pa.core_of[p][i]));
    if (const auto* current = dynamic_cast<const Population<FixedCompartment>*>(s.population)) {
      s.active = &current->state().active;
    } else if (const auto* conductance = dynamic_cast<const Population<FixedConductanceCompartment>*>(s.population)) {
      s.active = &conductance->state().active;
      s.updates_per_step = std::uint32_t(conductance->constants().substeps);  // the program runs once per substep
    }
    // Per neuron: synapses per destination core.
    std::vector<std::map<std::uint32_t, std::uint32_t>> per_core(gp.size);
    for (const auto& group : graph.groups) {
      if (group.source != p) continue;
      for (std::size_t n = 0; n < gp.size; ++n)
        for (std::uint32_t k = group.row_offsets[n]; k < group.row_offsets[n + 1]; ++k)
          ++per_core[n][local.at(pa.core_of[group.target][group.targets[k]])];
    }
    s.route_offsets.push_back(0);
    for (std::size_t n = 0; n < gp.size; ++n) {
      const CoreLocation from = s.external ? host_location() : where[std::size_t(s.core_of[n])];
      for (auto [core, synapses] : per_core[n]) {
        const MeshRoute m = route(from, where[core]);
        s.routes.push_back({core, synapses, m, message_ns(m)});
      }
      s.route_offsets.push_back(std::uint32_t(s.routes.size()));
    }
    sources_.push_back(std::move(s));
  }
  step_synops_.assign(cores_, 0);
  step_active_.assign(cores_, 0);
  step_inactive_.assign(cores_, 0);
  step_message_ns_.assign(cores_ + 1, 0.0);
}

void OperationCounter::record() {
  OperationCounts& c = record_.counts;
  for (const Source& s : sources_) {
    for (Index i : s.population->spikes()) {
      ++(s.external ? c.input_spikes : c.spikes);
      const std::size_t lane = s.external ? cores_ : std::size_t(s.core_of[i]);
      for (std::uint32_t k = s.route_offsets[i]; k < s.route_offsets[i + 1]; ++k) {
        const Route& r = s.routes[k];
        step_synops_[r.core] += r.synapses;
        ++c.messages;
        c.messages_in_tile += r.mesh.same_tile ? 1 : 0;
        c.hops_east_west += std::uint64_t(r.mesh.east_west);
        c.hops_north_south += std::uint64_t(r.mesh.north_south);
        c.chip_crossings += std::uint64_t(r.mesh.chip_crossings);
        step_message_ns_[lane] += r.message_ns;
      }
    }
    if (s.external) continue;
    for (std::size_t i = 0; i < s.core_of.size(); ++i) {
      const bool active = s.active == nullptr || (*s.active)[i] != 0;  // float models: every update counts as active
      (active ? step_active_ : step_inactive_)[std::size_t(s.core_of[i])] += s.updates_per_step;
    }
  }
  double busiest = step_message_ns_[cores_];
  for (std::size_t k = 0; k < cores_; ++k) {
    c.synaptic_ops += step_synops_[k];
    c.neuron_updates_active += step_active_[k];
    c.neuron_updates_inactive += step_inactive_[k];
    const double ns = step_synops_[k] * synaptic_op_.time_ns + step_active_[k] * active_.time_ns +
                      step_inactive_[k] * inactive_.time_ns + step_message_ns_[k];
    busiest = std::max(busiest, ns);
    step_synops_[k] = step_active_[k] = step_inactive_[k] = 0;
    step_message_ns_[k] = 0.0;
  }
  step_message_ns_[cores_] = 0.0;
  record_.step_busy_ns.push_back(busiest);
  ++c.steps;
}

void OperationCounter::restart() { record_ = {}; }

}  // namespace neuroshard::hw
