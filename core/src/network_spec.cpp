#include "neuroshard/core/network_spec.hpp"

#include <algorithm>

namespace neuroshard {

namespace {

template <class Populations>
std::string known_names(const Populations& populations) {
  std::string names;
  for (const auto& p : populations) names += (names.empty() ? "" : ", ") + p.name;
  return names.empty() ? "none" : names;
}

template <class Spec>
auto& find_population(Spec& spec, std::string_view name) {
  for (auto& p : spec.populations)
    if (p.name == name) return p;
  fail_parameter("network has no population named '{}'; it has: {}", name, known_names(spec.populations));
}

template <class Spec>
auto& find_projection(Spec& spec, std::string_view source, std::string_view target, std::string_view port) {
  for (auto& j : spec.projections)
    if (j.source == source && j.target == target && (port.empty() || j.port == port)) return j;
  fail_parameter("network has no projection {} -> {}{}{}", source, target, port.empty() ? "" : " port ", port);
}

}  // namespace

const NeuronValues* PopulationSpec::find_values(std::string_view variable) const {
  for (const auto& v : values)
    if (v.variable == variable) return &v;
  return nullptr;
}

void PopulationSpec::set_values(std::string variable, std::vector<double> new_values) {
  for (auto& v : values)
    if (v.variable == variable) {
      v.values = std::move(new_values);
      return;
    }
  values.push_back(NeuronValues{std::move(variable), std::move(new_values)});
}

PopulationSpec& NetworkSpec::add(PopulationSpec population) {
  if (has_population(population.name)) fail_parameter("population name '{}' is used twice", population.name);
  populations.push_back(std::move(population));
  return populations.back();
}

ProjectionSpec& NetworkSpec::add(ProjectionSpec projection) {
  population(projection.source);
  population(projection.target);
  projections.push_back(std::move(projection));
  return projections.back();
}

std::size_t NetworkSpec::monitor(MonitorSpec m) {
  population(m.population);
  monitors.push_back(std::move(m));
  return monitors.size() - 1;
}

PopulationSpec& NetworkSpec::population(std::string_view name) { return find_population(*this, name); }
const PopulationSpec& NetworkSpec::population(std::string_view name) const { return find_population(*this, name); }
bool NetworkSpec::has_population(std::string_view name) const {
  return std::any_of(populations.begin(), populations.end(), [&](const auto& p) { return p.name == name; });
}

ProjectionSpec& NetworkSpec::projection(std::string_view source, std::string_view target, std::string_view port) {
  return find_projection(*this, source, target, port);
}
const ProjectionSpec& NetworkSpec::projection(std::string_view source, std::string_view target,
                                              std::string_view port) const {
  return find_projection(*this, source, target, port);
}

void NetworkSpec::validate() const {
  for (std::size_t i = 0; i < populations.size(); ++i) {
    const auto& p = populations[i];
    if (p.size == 0) fail_parameter("population '{}': size must be > 0, got 0", p.name);
    if (p.model.empty()) fail_parameter("population '{}' has no model", p.name);
    for (std::size_t k = 0; k < i; ++k)
      if (populations[k].name == p.name) fail_parameter("population name '{}' is used twice", p.name);
    for (const auto& v : p.values)
      if (v.values.size() != p.size)
        fail_parameter("population '{}': {} values of '{}', expected one per neuron ({})", p.name, v.values.size(),
                       v.variable, p.size);
  }
  for (const auto& j : projections) {
    population(j.source);
    population(j.target);
    if (j.wiring.empty()) fail_parameter("projection {} -> {} has no connectivity", j.source, j.target);
  }
  for (const auto& m : monitors) population(m.population);
}

}  // namespace neuroshard
