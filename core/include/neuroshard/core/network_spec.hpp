#pragma once
// A network as plain data, apart from any simulation state: its partition's settings, its
// populations (model, size, parameters, per-neuron values), projections (source, target, port,
// wiring) and monitors. A Partition is built from one (Partition(spec)) and gives one back with
// what it has learned (Partition::spec()); the hardware layer rewrites one model by model, and
// NIR files are read into and written from one.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/core/model_spec.hpp"
#include "neuroshard/core/wiring.hpp"

namespace neuroshard {

// The order of the phases within a step.
enum class Schedule {
  // Every population integrates, then every one thresholds, then every projection delivers: a
  // zero-delay projection's spikes take effect in the next step (the reference order).
  ByPhase,
  // Population by population in the spec's order, each integrates, thresholds and delivers its
  // outgoing projections before the next integrates: a zero-delay projection into a later
  // population takes effect in the same step, one into itself or an earlier one in the next
  // (a feed-forward network listed in topological order, as NIR graphs run).
  ByPopulation,
};

struct PartitionConfig {
  double dt_ms = 0.1;
  std::uint64_t seed = 0;
  std::uint64_t key = 0;          // identifies the partition in the seed (for example an expert index)
  double max_delay_ms = 25.0;     // length of the spike queues: the longest delay a projection may have
  // Treat subnormal floats as zero while the partition advances (flush-to-zero, denormals-are-
  // zero). Off: IEEE arithmetic throughout. On: faster where conductances decay through the
  // subnormal range. A subnormal conductance's term in dv is far below half an ulp of a
  // membrane potential of millivolt size, so for such models the spikes and weights are the
  // same bits either way; only the subnormal tails of the decaying variables read as zero.
  bool flush_subnormals = false;
  Schedule schedule = Schedule::ByPhase;
};

// Values of one of a model's variables, one per neuron, written once the population is built
// (for example each neuron's learned theta).
struct NeuronValues {
  std::string variable;
  std::vector<double> values;
};

struct PopulationSpec {
  std::string name;
  std::size_t size = 0;
  ModelSpec model;
  std::vector<NeuronValues> values{};

  // The values given for `variable`, or nullptr.
  const NeuronValues* find_values(std::string_view variable) const;
  void set_values(std::string variable, std::vector<double> values);
};

struct ProjectionSpec {
  std::string source, target, port;
  Wiring wiring;
};

enum class MonitorKind { SpikeCounts, FirstSpikes, Spikes, State };

struct MonitorSpec {
  MonitorKind kind = MonitorKind::SpikeCounts;
  std::string population;
  std::string variable{};       // MonitorKind::State only
  std::vector<Index> neurons{};  // MonitorKind::State only
};

struct NetworkSpec {
  PartitionConfig partition{};
  std::vector<PopulationSpec> populations{};
  std::vector<ProjectionSpec> projections{};
  std::vector<MonitorSpec> monitors{};

  template <NeuronModel M>
  PopulationSpec& add_population(std::string name, std::size_t size, const typename M::Parameters& parameters = {}) {
    return add(PopulationSpec{std::move(name), size, ModelSpec::of<M>(parameters)});
  }
  PopulationSpec& add(PopulationSpec population);  // refuses a name used twice
  template <class Connectivity, class... Rule>
  ProjectionSpec& connect(std::string source, std::string target, std::string port, Connectivity connectivity,
                          Rule... rule) {
    return add(ProjectionSpec{std::move(source), std::move(target), std::move(port),
                              Wiring::of(std::move(connectivity), std::move(rule)...)});
  }
  ProjectionSpec& add(ProjectionSpec projection);  // refuses populations the spec does not have
  std::size_t monitor(MonitorSpec monitor);        // returns the monitor's index (Partition::monitor)

  // Lookups; a ParameterError naming the known ones when there is no such population or projection.
  PopulationSpec& population(std::string_view name);
  const PopulationSpec& population(std::string_view name) const;
  bool has_population(std::string_view name) const;
  // The projection from `source` into `target`'s `port` (any port if empty).
  ProjectionSpec& projection(std::string_view source, std::string_view target, std::string_view port = {});
  const ProjectionSpec& projection(std::string_view source, std::string_view target, std::string_view port = {}) const;

  // Consistency a partition would otherwise find later: sizes, names, value counts.
  void validate() const;
};

}  // namespace neuroshard
