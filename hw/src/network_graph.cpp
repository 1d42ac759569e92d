#include "neuroshard/hw/network_graph.hpp"

#include <algorithm>

#include "neuroshard/core/error.hpp"
#include "form_rewrite.hpp"

namespace neuroshard::hw {

std::size_t NetworkGraph::add_population(GraphPopulation population) {
  if (population.size == 0) fail_parameter("graph '{}': population '{}' has size 0", name, population.name);
  if (!population.threshold_ids.empty() && population.threshold_ids.size() != population.size)
    fail_parameter("graph '{}': population '{}' has {} threshold ids, expected {} (one per neuron) or none", name,
                   population.name, population.threshold_ids.size(), population.size);
  for (const auto& p : populations)
    if (p.name == population.name) fail_parameter("graph '{}': population name '{}' is used twice", name, p.name);
  populations.push_back(std::move(population));
  return populations.size() - 1;
}

std::size_t NetworkGraph::population_index(const std::string& wanted) const {
  std::string known;
  for (std::size_t i = 0; i < populations.size(); ++i) {
    if (populations[i].name == wanted) return i;
    known += (known.empty() ? "" : ", ") + populations[i].name;
  }
  fail_parameter("graph '{}' has no population '{}'; it has: {}", name, wanted, known);
}

std::size_t NetworkGraph::add_group(GraphGroup g) {
  if (g.source >= populations.size() || g.target >= populations.size())
    fail_parameter("graph '{}': group '{}' names population {} -> {}, but there are {}", name, g.name, g.source, g.target,
                   populations.size());
  const auto& src = populations[g.source];
  const auto& tgt = populations[g.target];
  if (tgt.external) fail_parameter("graph '{}': group '{}' targets the external population '{}'", name, g.name, tgt.name);
  if (g.row_offsets.size() != src.size + 1 || g.row_offsets.back() != g.targets.size())
    fail_parameter("graph '{}': group '{}' row_offsets must have {} entries ending at {}", name, g.name, src.size + 1,
                   g.targets.size());
  for (std::size_t s = 0; s < src.size; ++s) {
    if (g.row_offsets[s] > g.row_offsets[s + 1]) fail_parameter("graph '{}': group '{}' row_offsets decrease at {}", name, g.name, s);
    for (std::uint32_t k = g.row_offsets[s]; k < g.row_offsets[s + 1]; ++k) {
      if (g.targets[k] >= tgt.size)
        fail_parameter("graph '{}': group '{}' targets neuron {} of '{}', which has {}", name, g.name, g.targets[k],
                       tgt.name, tgt.size);
      if (k > g.row_offsets[s] && g.targets[k] <= g.targets[k - 1])
        fail_parameter("graph '{}': group '{}' targets of source {} must be sorted and distinct", name, g.name, s);
    }
  }
  groups.push_back(std::move(g));
  return groups.size() - 1;
}

namespace {
template <class TargetsOf>
GraphGroup pattern_group(std::string name, std::size_t source, std::size_t target, SynapseFormat format,
                         std::size_t sources, TargetsOf&& targets_of) {
  GraphGroup g{std::move(name), source, target, {0}, {}, format};
  for (std::size_t s = 0; s < sources; ++s) {
    targets_of(s, g.targets);
    g.row_offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  return g;
}
}  // namespace

std::size_t NetworkGraph::add_dense(std::string group, std::size_t source, std::size_t target, SynapseFormat format) {
  const std::size_t n = populations.at(target).size;
  return add_group(pattern_group(std::move(group), source, target, format, populations.at(source).size,
                                 [n](std::size_t, std::vector<Index>& t) {
                                   for (std::size_t j = 0; j < n; ++j) t.push_back(Index(j));
                                 }));
}

std::size_t NetworkGraph::add_one_to_one(std::string group, std::size_t source, std::size_t target, SynapseFormat format) {
  if (populations.at(source).size != populations.at(target).size)
    fail_parameter("graph '{}': one-to-one group '{}' needs equal sizes", name, group);
  return add_group(pattern_group(std::move(group), source, target, format, populations.at(source).size,
                                 [](std::size_t s, std::vector<Index>& t) { t.push_back(Index(s)); }));
}

std::size_t NetworkGraph::add_all_but_self(std::string group, std::size_t source, std::size_t target, SynapseFormat format) {
  const std::size_t n = populations.at(target).size;
  if (populations.at(source).size != n) fail_parameter("graph '{}': all-but-self group '{}' needs equal sizes", name, group);
  return add_group(pattern_group(std::move(group), source, target, format, n, [n](std::size_t s, std::vector<Index>& t) {
    for (std::size_t j = 0; j < n; ++j)
      if (j != s) t.push_back(Index(j));
  }));
}

NetworkGraph expert_graph(const NetworkSpec& mapped, std::string name, int weight_bits,
                          std::vector<std::int32_t> threshold_ids) {
  NetworkGraph g;
  g.name = std::move(name);
  for (const PopulationSpec& p : mapped.populations)
    g.add_population({p.name, p.size, is_source(mapped, p.name), p.name == "exc" ? std::move(threshold_ids)
                                                                                  : std::vector<std::int32_t>{}});
  for (const ProjectionSpec& j : mapped.projections) {
    const std::string group = fmt::format("{} -> {}", report_name(j.source), report_name(j.target));
    const std::size_t source = g.population_index(j.source), target = g.population_index(j.target);
    if (j.wiring.is<models::Dense>()) {
      const Eigen::MatrixXf d = dense_delays_ms(j.wiring.connectivity<models::Dense>());
      const bool delays = (d.array() > 0.f).any();
      g.add_dense(group, source, target, {weight_bits, false, delays, false});
    } else if (j.wiring.is<models::OneToOne>()) {
      g.add_one_to_one(group, source, target, {weight_bits, false, false, false});
    } else if (j.wiring.is<models::AllToAllButSelf>()) {
      g.add_all_but_self(group, source, target, {weight_bits, false, false, false});
    } else {
      fail_parameter("expert_graph: projection {} -> {} has connectivity '{}', not one of a float-current form",
                     j.source, j.target, j.wiring.name());
    }
  }
  return g;
}

}  // namespace neuroshard::hw
