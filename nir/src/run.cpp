// Running a lowered NIR graph on simulate_nir.py's input JSON (run.hpp).
#include "neuroshard/nir/run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/spike_list_source.hpp"
#include "neuroshard/nir/graph.hpp"
#include "neuroshard/nir/lowering.hpp"

namespace neuroshard::nir {

namespace {

using json = nlohmann::json;

std::string_view nir_type(std::string_view model) {
  if (model == models::NirLif::name) return "LIF";
  if (model == models::NirIf::name) return "IF";
  if (model == models::NirCubaLif::name) return "CubaLIF";
  return model;
}

// The spikes of one Input node: a dense raster (steps x n) or events.
std::vector<models::SpikeListSource::Spike> input_spikes(const std::string& name, const json& given, std::size_t n,
                                                         Step steps, double dt_ms) {
  std::vector<models::SpikeListSource::Spike> spikes;
  std::set<std::pair<Step, Index>> seen;
  auto add = [&](Step t, Index i, std::string_view where) {
    if (t < 0 || t >= steps || i >= n)
      throw NirError(fmt::format("input '{}': {} (step {}, index {}) is outside steps = {}, N = {}", name, where, t, i, steps, n));
    if (!seen.insert({t, i}).second)
      throw NirError(fmt::format("input '{}': two spikes at step {}, index {}; a step holds one spike (value 1) at most",
                                 name, t, i));
    spikes.push_back({double(t) * dt_ms, i});
  };
  if (given.is_object()) {
    for (const auto& e : given.value("events", json::array())) {
      if (!e.is_array() || e.size() != 2) throw NirError(fmt::format("input '{}': event {} is not [step, index]", name, e.dump()));
      add(e[0].get<Step>(), e[1].get<Index>(), "event");
    }
    return spikes;
  }
  if (!given.is_array()) throw NirError(fmt::format("input '{}': neither a raster (steps x {}) nor {{\"events\": ...}}", name, n));
  for (std::size_t t = 0; t < given.size() && Step(t) < steps; ++t) {
    const json& row = given[t];
    if (!row.is_array() || row.size() != n)
      throw NirError(fmt::format("input '{}': raster row {} has {} values, expected {}", name, t, row.size(), n));
    for (std::size_t i = 0; i < n; ++i) {
      const double v = row[i].get<double>();
      if (v == 1.0)
        add(Step(t), Index(i), "value");
      else if (v != 0.0)
        throw NirError(fmt::format("input '{}': value {} at step {}, index {}; a spike is 0 or 1", name, v, t, i));
    }
  }
  return spikes;
}

json spike_steps(const std::vector<SpikeEvent>& events, std::size_t n) {
  std::vector<std::vector<Step>> steps(n);
  for (const auto& e : events) steps[e.neuron].push_back(e.step);
  return steps;
}

}  // namespace

double run_step(const json& input, std::optional<double> dt) {
  const double step = dt ? *dt : input.value("dt", 0.0);
  if (!(step > 0) || !std::isfinite(step)) throw NirError("give a positive dt (--dt, or \"dt\" in the input JSON)");
  return step;
}

Step set_inputs(NetworkSpec& spec, const json& input) {
  const json inputs = input.value("inputs", json::object());
  Step steps = input.value("steps", Step{-1});
  if (steps < 0)
    for (const auto& [name, given] : inputs.items())
      if (given.is_array()) steps = std::max(steps, Step(given.size()));
  if (steps < 0) throw NirError("give \"steps\" in the input JSON (no dense raster to take it from)");
  std::set<std::string> known;
  for (auto& population : spec.populations) {
    if (!population.model.is<models::SpikeListSource>()) continue;
    known.insert(population.name);
    if (!inputs.contains(population.name)) continue;  // no input: silent, as in the reference
    population.model = ModelSpec::of<models::SpikeListSource>(
        {input_spikes(population.name, inputs[population.name], population.size, steps, spec.partition.dt_ms)});
  }
  for (const auto& [name, given] : inputs.items())
    if (!known.count(name)) throw NirError(fmt::format("input given for '{}', which is not an Input node of the graph", name));
  return steps;
}

json run(const NetworkSpec& spec, Step steps) {
  Partition partition(spec);
  partition.run_steps(steps);
  json result{{"steps", steps}, {"order", json::array()}, {"outputs", json::object()}, {"nodes", json::object()}};
  for (const auto& p : spec.populations) result["order"].push_back(p.name);
  for (std::size_t m = 0; m < spec.monitors.size(); ++m) {
    const MonitorSpec& monitor = spec.monitors[m];
    const PopulationBase& population = partition.population(monitor.population);
    const std::size_t n = population.size();
    if (monitor.kind == MonitorKind::State) {  // an Output's "u"
      const auto& trace = partition.monitor_as<StateTraceMonitor>(m);
      std::vector<double> counts(n, 0.0);
      std::vector<std::vector<Step>> nonzero(n);
      for (std::size_t t = 0; t < trace.steps_recorded(); ++t)
        for (std::size_t i = 0; i < n; ++i) {
          const double u = trace.at(t, i);
          counts[i] += u;
          if (u != 0.0) nonzero[i].push_back(Step(t));
        }
      result["outputs"][monitor.population] = {{"counts", counts}, {"spike_steps", nonzero}};
    } else if (monitor.kind == MonitorKind::Spikes) {
      const auto& raster = partition.monitor_as<SpikeRasterMonitor>(m);
      std::vector<std::uint64_t> counts(n, 0);
      for (const auto& e : raster.events()) ++counts[e.neuron];
      json node{{"type", nir_type(population.model_name())}, {"spike_counts", counts},
                {"spike_steps", spike_steps(raster.events(), n)}};
      std::vector<double> v(n), i(n);
      for (std::size_t k = 0; k < n; ++k) v[k] = population.read(population.variable_index("v"), Index(k));
      node["v_final"] = v;
      if (population.model_name() == models::NirCubaLif::name) {
        for (std::size_t k = 0; k < n; ++k) i[k] = population.read(population.variable_index("i"), Index(k));
        node["i_final"] = i;
      }
      result["nodes"][monitor.population] = node;
    }
  }
  return result;
}

json run_nir(const std::filesystem::path& graph, const json& input, std::optional<double> dt) {
  const double step = run_step(input, dt);
  NetworkSpec spec = load_nir(graph, step);
  const Step steps = set_inputs(spec, input);
  json result = run(spec, steps);
  result["file"] = graph.string();
  result["dt"] = step;
  return result;
}

}  // namespace neuroshard::nir
