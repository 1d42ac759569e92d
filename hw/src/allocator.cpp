#include "neuroshard/hw/allocator.hpp"

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <set>
#include <tuple>

#include "neuroshard/core/error.hpp"
#include "neuroshard/hw/placement.hpp"
#include "neuroshard/hw/synapse_memory.hpp"

namespace neuroshard::hw {

CoreUsage& CoreUsage::operator+=(const CoreUsage& o) {
  compartments += o.compartments;
  input_axons += o.input_axons;
  output_axons += o.output_axons;
  synapse_bits += o.synapse_bits;
  synapses += o.synapses;
  synapse_blocks += o.synapse_blocks;
  threshold_configurations += o.threshold_configurations;
  synapse_configurations += o.synapse_configurations;
  return *this;
}

std::size_t PartitionAllocation::core_count() const {
  std::size_t n = 0;
  for (const auto& p : populations) n += p.cores.size();
  return n;
}

CoreUsage Allocation::total() const {
  CoreUsage u;
  for (const auto& c : cores) u += c.usage;
  return u;
}

namespace {

// A population cut into parts: the neurons of each part, and each neuron's part and position in it.
struct Split {
  std::vector<std::vector<Index>> parts;
  std::vector<std::int32_t> part_of;
  std::vector<Index> local_of;
};

Split make_split(const GraphPopulation& p, std::size_t n, bool by_threshold) {
  std::vector<Index> order(p.size);
  for (std::size_t i = 0; i < p.size; ++i) order[i] = Index(i);
  if (by_threshold && !p.threshold_ids.empty())
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return p.threshold_ids[a] < p.threshold_ids[b]; });
  Split s;
  s.parts.resize(n);
  s.part_of.assign(p.size, -1);
  s.local_of.assign(p.size, 0);
  const std::size_t q = p.size / n, r = p.size % n;
  std::size_t next = 0;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < q + (k < r ? 1 : 0); ++i) {
      const Index neuron = order[next++];
      s.part_of[neuron] = std::int32_t(k);
      s.local_of[neuron] = Index(s.parts[k].size());
      s.parts[k].push_back(neuron);
    }
  return s;
}

// Usage of every part of population `pop`, except output axons (they depend on other splits).
std::vector<CoreUsage> part_usage(const NetworkGraph& g, std::size_t pop, const Split& split, const SynapseEncoding& enc) {
  const std::size_t n = split.parts.size();
  std::vector<CoreUsage> usage(n);
  const auto& population = g.populations[pop];
  for (std::size_t k = 0; k < n; ++k) {
    usage[k].compartments = std::int64_t(split.parts[k].size());
    std::set<std::int32_t> ids;
    for (Index i : split.parts[k]) ids.insert(population.threshold_ids.empty() ? 0 : population.threshold_ids[i]);
    usage[k].threshold_configurations = std::int64_t(ids.size());
  }
  std::vector<std::vector<Index>> local(n);  // one source's targets on each part, as local indices
  for (const auto& group : g.groups) {
    if (group.target != pop) continue;
    std::vector<bool> reached(n, false);
    for (std::size_t s = 0; s + 1 < group.row_offsets.size(); ++s) {
      for (auto& l : local) l.clear();
      for (std::uint32_t k = group.row_offsets[s]; k < group.row_offsets[s + 1]; ++k) {
        const Index t = group.targets[k];
        local[std::size_t(split.part_of[t])].push_back(split.local_of[t]);
      }
      for (std::size_t part = 0; part < n; ++part) {
        auto& targets = local[part];
        if (targets.empty()) continue;
        if (!std::is_sorted(targets.begin(), targets.end())) std::sort(targets.begin(), targets.end());
        const AxonStorage storage = axon_storage(targets, group.format, enc);
        CoreUsage& u = usage[part];
        ++u.input_axons;
        u.synapses += std::int64_t(targets.size());
        u.synapse_bits += storage.bits;
        u.synapse_blocks += storage.blocks;
        reached[part] = true;
      }
    }
    for (std::size_t k = 0; k < n; ++k) usage[k].synapse_configurations += reached[k] ? 1 : 0;
  }
  return usage;
}

// Output axons of every part of `pop`: one per (neuron, destination core) pair.
std::vector<std::int64_t> output_axons(const NetworkGraph& g, std::size_t pop, const Split& own,
                                       const std::function<const Split&(std::size_t)>& split_of) {
  std::vector<std::int64_t> out(own.parts.size(), 0);
  std::vector<std::size_t> last_source;  // per destination part: the last source counted there
  for (const auto& group : g.groups) {
    if (group.source != pop) continue;
    const Split& target = group.target == pop ? own : split_of(group.target);
    last_source.assign(target.parts.size(), SIZE_MAX);
    for (std::size_t s = 0; s + 1 < group.row_offsets.size(); ++s)
      for (std::uint32_t k = group.row_offsets[s]; k < group.row_offsets[s + 1]; ++k) {
        const auto destination = std::size_t(target.part_of[group.targets[k]]);
        if (last_source[destination] == s) continue;
        last_source[destination] = s;
        ++out[std::size_t(own.part_of[s])];
      }
  }
  return out;
}

struct Excess {
  std::string resource;
  std::int64_t need, limit;
};

// The resources the worst part of a split exceeds.
std::vector<Excess> excesses(const std::vector<CoreUsage>& usage, const CoreLimits& l, bool check_thresholds) {
  CoreUsage worst;
  for (const auto& u : usage) {
    worst.compartments = std::max(worst.compartments, u.compartments);
    worst.input_axons = std::max(worst.input_axons, u.input_axons);
    worst.output_axons = std::max(worst.output_axons, u.output_axons);
    worst.synapse_bits = std::max(worst.synapse_bits, u.synapse_bits);
    worst.threshold_configurations = std::max(worst.threshold_configurations, u.threshold_configurations);
  }
  std::vector<Excess> e;
  if (worst.compartments > l.compartments) e.push_back({"compartments", worst.compartments, l.compartments});
  if (worst.input_axons > l.input_axons) e.push_back({"input_axons", worst.input_axons, l.input_axons});
  if (worst.output_axons > l.output_axons) e.push_back({"output_axons", worst.output_axons, l.output_axons});
  if (worst.synapse_bits > l.synapse_memory_bits) e.push_back({"synapse_memory_bits", worst.synapse_bits, l.synapse_memory_bits});
  if (check_thresholds && l.threshold_configurations > 0 && worst.threshold_configurations > l.threshold_configurations)
    e.push_back({"threshold_configurations", worst.threshold_configurations, l.threshold_configurations});
  return e;
}

// (the exceeded resources, a sentence with the numbers)
std::pair<std::string, std::string> describe(const std::vector<Excess>& e, std::size_t cores) {
  std::string limit, detail;
  for (const auto& x : e) {
    limit += (limit.empty() ? "" : ", ") + x.resource;
    detail += fmt::format("{}with {} core{} a core would need {} {} (limit {})", detail.empty() ? "" : "; ", cores,
                          cores == 1 ? "" : "s", x.need, x.resource, x.limit);
  }
  return {limit.empty() ? "none" : limit, detail};
}

struct PartitionPlan {
  std::vector<Split> splits;          // per population (external: empty)
  std::vector<std::vector<CoreUsage>> usage;
  std::vector<PopulationSplit> report;
};

PartitionPlan plan_partition(const NetworkGraph& g, const ResourceProfile& profile, const AllocationOptions& options) {
  // Where thresholds per core are limited, neurons are grouped by threshold: a split policy then
  // needs fewer cores, and clustering replaces each core's narrow range of thresholds.
  const bool by_threshold = profile.core.threshold_configurations > 0;
  const bool check_thresholds = options.thresholds == ThresholdPolicy::SplitCores;
  const std::size_t pops = g.populations.size();
  PartitionPlan plan;
  plan.splits.resize(pops);
  plan.usage.resize(pops);
  std::vector<std::size_t> n(pops, 0);
  for (std::size_t p = 0; p < pops; ++p)
    if (!g.populations[p].external)
      n[p] = std::max<std::size_t>(1, (g.populations[p].size + std::size_t(profile.core.compartments) - 1) /
                                          std::size_t(profile.core.compartments));
  const auto split_of = [&](std::size_t p) -> const Split& { return plan.splits[p]; };
  std::vector<bool> splittable(pops, false);  // one neuron per core fits (output axons apart)

  for (bool changed = true; changed;) {
    for (std::size_t p = 0; p < pops; ++p) {
      const auto& population = g.populations[p];
      if (population.external) continue;
      for (;;) {
        if (n[p] > population.size)  // the last split tried, one neuron per core, is in plan.usage[p]
          fail_parameter("graph '{}': population '{}' does not fit even one neuron per core of profile '{}': {}",
                         g.name, population.name, profile.name,
                         describe(excesses(plan.usage[p], profile.core, check_thresholds), population.size).second);
        plan.splits[p] = make_split(population, n[p], by_threshold);
        plan.usage[p] = part_usage(g, p, plan.splits[p], profile.synapses);
        if (excesses(plan.usage[p], profile.core, check_thresholds).empty()) break;
        // A part holding a neuron needs at least what that neuron needs alone (its fan-in, a word per
        // synapse): what one neuron per core exceeds, no split fixes. Fail now, not after trying them all.
        if (!splittable[p]) {
          const Split alone = make_split(population, population.size, by_threshold);
          const auto e = excesses(part_usage(g, p, alone, profile.synapses), profile.core, check_thresholds);
          std::string detail;
          for (const auto& x : e)
            detail += fmt::format("{}{}: needs {} even with one neuron per core, limit {} per core{}",
                                  detail.empty() ? "" : "; ", x.resource, x.need, x.limit,
                                  x.resource == "input_axons" ? " (splitting a population does not lower its fan-in)"
                                                              : "");
          if (!e.empty())
            fail_parameter("graph '{}': population '{}' fits no core of profile '{}' however it is split: {}", g.name,
                           population.name, profile.name, detail);
          splittable[p] = true;
        }
        // Cutting runs of synapses only adds headers and rounding, so no split holds fewer bits
        // than one core does: fewer than total / limit cores cannot fit, skip them.
        std::size_t next = n[p] + 1;
        if (n[p] == 1) {
          const auto total = std::size_t(plan.usage[p][0].synapse_bits);
          const auto limit = std::size_t(profile.core.synapse_memory_bits);
          next = std::max(next, std::min(population.size, (total + limit - 1) / limit));
        }
        n[p] = next;
      }
      for (const auto& u : plan.usage[p])
        if (u.synapse_configurations > profile.core.synapse_configurations)
          fail_parameter("graph '{}': population '{}' receives {} synapse groups, more than the {} synapse "
                         "configurations of a core of profile '{}'", g.name, population.name, u.synapse_configurations,
                         profile.core.synapse_configurations, profile.name);
    }
    changed = false;
    for (std::size_t p = 0; p < pops; ++p) {
      if (g.populations[p].external) continue;
      const auto out = output_axons(g, p, plan.splits[p], split_of);
      for (std::size_t k = 0; k < out.size(); ++k) plan.usage[p][k].output_axons = out[k];
      if (*std::max_element(out.begin(), out.end()) > profile.core.output_axons) {
        ++n[p];
        changed = true;
      }
    }
  }

  // What one core fewer would have exceeded, the other splits fixed.
  for (std::size_t p = 0; p < pops; ++p) {
    const auto& population = g.populations[p];
    PopulationSplit r;
    r.population = population.name;
    r.size = population.size;
    r.external = population.external;
    if (!population.external && n[p] > 1) {
      const Split fewer = make_split(population, n[p] - 1, by_threshold);
      auto usage = part_usage(g, p, fewer, profile.synapses);
      const auto out = output_axons(g, p, fewer, split_of);
      for (std::size_t k = 0; k < out.size(); ++k) usage[k].output_axons = out[k];
      std::tie(r.limit, r.detail) = describe(excesses(usage, profile.core, check_thresholds), n[p] - 1);
    }
    plan.report.push_back(std::move(r));
  }
  return plan;
}

}  // namespace

Allocation allocate(std::span<const NetworkGraph> graphs, const ResourceProfile& profile, const AllocationOptions& options) {
  Allocation a;
  a.limits = profile.core;
  a.layout = profile.chip;
  a.placement = options.placement;
  for (std::size_t pi = 0; pi < graphs.size(); ++pi) {
    const NetworkGraph& g = graphs[pi];
    PartitionPlan plan = plan_partition(g, profile, options);
    PartitionAllocation pa;
    pa.name = g.name;
    pa.core_of.resize(g.populations.size());
    for (std::size_t p = 0; p < g.populations.size(); ++p) {
      pa.core_of[p].assign(g.populations[p].size, -1);
      for (std::size_t k = 0; k < plan.splits[p].parts.size(); ++k) {
        Core core{pi, p, k, plan.splits[p].parts[k], plan.usage[p][k], {}};
        for (Index neuron : core.neurons) pa.core_of[p][neuron] = std::int32_t(a.cores.size());
        plan.report[p].cores.push_back(a.cores.size());
        pa.used += core.usage;
        a.cores.push_back(std::move(core));
      }
    }
    pa.populations = std::move(plan.report);
    a.partitions.push_back(std::move(pa));
  }
  place(a, graphs, options.placement);
  return a;
}

namespace {

nlohmann::json usage_json(const CoreUsage& u) {
  return {{"compartments", u.compartments},   {"input_axons", u.input_axons},
          {"output_axons", u.output_axons},   {"synapse_bits", u.synapse_bits},
          {"synapses", u.synapses},           {"synapse_blocks", u.synapse_blocks},
          {"threshold_configurations", u.threshold_configurations},
          {"synapse_configurations", u.synapse_configurations}};
}

nlohmann::json utilisation_json(const CoreUsage& u, std::size_t cores, const CoreLimits& l) {
  const double n = cores ? double(cores) : 1.0;
  return {{"compartments", u.compartments / (n * l.compartments)},
          {"input_axons", u.input_axons / (n * l.input_axons)},
          {"output_axons", u.output_axons / (n * l.output_axons)},
          {"synapse_memory", u.synapse_bits / (n * l.synapse_memory_bits)}};
}

}  // namespace

nlohmann::json Allocation::to_json() const {
  using nlohmann::json;
  json parts = json::array();
  for (const auto& pa : partitions) {
    json pops = json::array();
    for (const auto& ps : pa.populations) {
      CoreUsage used;
      for (std::size_t c : ps.cores) used += cores[c].usage;
      pops.push_back({{"name", ps.population},
                      {"size", ps.size},
                      {"external", ps.external},
                      {"cores", ps.cores.size()},
                      {"core_ids", ps.cores},
                      {"split_limit", ps.limit},
                      {"split_detail", ps.detail},
                      {"used", usage_json(used)},
                      {"utilisation", utilisation_json(used, ps.cores.size(), limits)}});
    }
    parts.push_back({{"name", pa.name},
                     {"cores", pa.core_count()},
                     {"chips", pa.chips},
                     {"used", usage_json(pa.used)},
                     {"utilisation", utilisation_json(pa.used, pa.core_count(), limits)},
                     {"populations", pops}});
  }
  json core_list = json::array();
  for (std::size_t i = 0; i < cores.size(); ++i) {
    const Core& c = cores[i];
    core_list.push_back({{"id", i},
                         {"partition", partitions[c.partition].name},
                         {"population", partitions[c.partition].populations[c.population].population},
                         {"part", c.part},
                         {"chip", c.location.chip},
                         {"slot", c.location.slot},
                         {"tile", {c.location.tile_x, c.location.tile_y}},
                         {"used", usage_json(c.usage)}});
  }
  const CoreUsage t = total();
  return {{"placement", placement == PlacementStrategy::Greedy ? "greedy" : "traffic_aware"},
          {"total",
           {{"cores", cores.size()},
            {"chips", chips},
            {"used", usage_json(t)},
            {"utilisation", utilisation_json(t, cores.size(), limits)}}},
          {"partitions", parts},
          {"cores", core_list}};
}

std::string Allocation::to_table() const {
  std::string out = fmt::format("{:<16} {:<6} {:>6} {:>5} {:>6} {:>10} {:>12} {:>7} {:>7}  {}\n", "partition",
                                "pop", "size", "cores", "chips", "synapses", "syn bits", "cx use", "mem use",
                                "split forced by");
  for (const auto& pa : partitions)
    for (const auto& ps : pa.populations) {
      if (ps.external) continue;
      CoreUsage used;
      for (std::size_t c : ps.cores) used += cores[c].usage;
      const double n = double(ps.cores.size());
      out += fmt::format("{:<16} {:<6} {:>6} {:>5} {:>6} {:>10} {:>12} {:>6.1f}% {:>6.1f}%  {}\n", pa.name,
                         ps.population, ps.size, ps.cores.size(), pa.chips.size(), used.synapses, used.synapse_bits,
                         100.0 * used.compartments / (n * limits.compartments),
                         100.0 * used.synapse_bits / (n * limits.synapse_memory_bits), ps.limit);
    }
  const CoreUsage t = total();
  const double n = cores.empty() ? 1.0 : double(cores.size());
  out += fmt::format("{:<16} {:<6} {:>6} {:>5} {:>6} {:>10} {:>12} {:>6.1f}% {:>6.1f}%\n", "total", "", t.compartments,
                     cores.size(), chips, t.synapses, t.synapse_bits, 100.0 * t.compartments / (n * limits.compartments),
                     100.0 * t.synapse_bits / (n * limits.synapse_memory_bits));
  return out;
}

}  // namespace neuroshard::hw
