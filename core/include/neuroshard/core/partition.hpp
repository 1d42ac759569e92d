#pragma once
// A partition is an isolated sub-network: its populations, projections, spike queues, random
// stream and monitors, built from a NetworkSpec or declared piece by piece. It advances on its own, so partitions can run on any thread (or process)
// and give the same spikes. An ensemble expert is one partition.
#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "neuroshard/core/monitor.hpp"
#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/core/population.hpp"
#include "neuroshard/core/projection.hpp"
#include "neuroshard/core/projection_site.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/core/time.hpp"

namespace neuroshard {

class Partition {
 public:
  explicit Partition(const PartitionConfig& config = {});
  // The network `spec` describes: its populations (with their per-neuron values), projections
  // and monitors, in the spec's order.
  explicit Partition(const NetworkSpec& spec);
  Partition(const Partition&) = delete;
  Partition& operator=(const Partition&) = delete;

  const PartitionConfig& config() const { return config_; }
  const TimeGrid& time() const { return time_; }
  Step now() const { return now_; }
  RandomStream& rng() { return rng_; }
  Step max_delay_steps() const { return max_delay_steps_; }

  template <NeuronModel M>
  Population<M>& add_population(std::string name, std::size_t size, const typename M::Parameters& parameters = {}) {
    return static_cast<Population<M>&>(add(PopulationSpec{std::move(name), size, ModelSpec::of<M>(parameters)}));
  }
  PopulationBase& add(const PopulationSpec& population);

  // Connects source to target's input `port` as described by `spec` (Dense, Sparse, OneToOne,
  // AllToAllButSelf, ...), optionally with a plasticity rule.
  template <class Spec, class... Rule>
    requires ConnectivitySpec<Spec, Rule...>
  auto& connect(PopulationBase& source, PopulationBase& target, std::string_view port, const Spec& spec, Rule&&... rule) {
    Wiring wiring = Wiring::of(spec, std::decay_t<Rule>(rule)...);
    ProjectionSite site{source, target, port, time_, rng_};
    auto projection = spec.build(site, std::forward<Rule>(rule)...);
    auto& ref = *projection;
    adopt(std::move(projection), std::move(wiring));
    return ref;
  }
  ProjectionBase& connect(PopulationBase& source, PopulationBase& target, std::string_view port, const Wiring& wiring);

  SpikeCountMonitor& monitor_spike_counts(const PopulationBase& population);
  FirstSpikeMonitor& monitor_first_spikes(const PopulationBase& population);
  SpikeRasterMonitor& monitor_spikes(const PopulationBase& population);
  StateTraceMonitor& monitor_state(const PopulationBase& population, std::string_view variable,
                                   std::vector<Index> neurons);

  std::size_t monitor(const MonitorSpec& monitor);  // returns its index
  Monitor& monitor(std::size_t index) const;
  template <class T>
  T& monitor_as(std::size_t index) const {
    auto* monitor = dynamic_cast<T*>(&this->monitor(index));
    if (!monitor) fail_parameter("monitor {} is not of the kind asked for", index);
    return *monitor;
  }

  // What this partition is now, as a spec: its populations with the current values of the
  // variables their models learn, its projections with their current weights, its monitors.
  NetworkSpec spec() const;

  void set_learning(bool on) { learning_ = on; }
  bool learning() const { return learning_; }

  void step();
  void run_steps(Step steps);
  void run(double duration_ms) { run_steps(time_.steps(duration_ms)); }

  // Like run_steps, except that once the network is quiet the rest of the steps is advanced in
  // closed form at once: quiet means no spike for the spike queues' length (none in flight), no
  // projection that drives without spikes, no monitor that samples every step, and every
  // population quiet for the remaining steps (RelaxableModel: no input, no neuron able to fire,
  // conductances negligible). Checked every kQuietCheckSteps steps. The closed form is exact for
  // the models' update rules in real arithmetic but not bit for bit that of stepping: a named
  // mode, for rests. Returns the steps advanced in closed form.
  Step run_steps_relaxed(Step steps);
  Step run_relaxed(double duration_ms) { return run_steps_relaxed(time_.steps(duration_ms)); }
  static constexpr Step kQuietCheckSteps = 10;

  PopulationBase& population(std::string_view name) const;
  // The population called `name`, which must be of model M (a ParameterError naming both otherwise).
  template <NeuronModel M>
  Population<M>& population_as(std::string_view name) const {
    auto& found = population(name);
    auto* typed = dynamic_cast<Population<M>*>(&found);
    if (!typed) fail_parameter("population '{}' is of model '{}', not '{}'", name, found.model_name(), M::name);
    return *typed;
  }
  const std::vector<std::unique_ptr<PopulationBase>>& populations() const { return populations_; }
  const std::vector<std::unique_ptr<ProjectionBase>>& projections() const { return projections_; }
  std::uint64_t synaptic_events() const;

 private:
  void adopt(std::unique_ptr<ProjectionBase> projection, Wiring wiring);
  template <class T>
  T& adopt_monitor(std::unique_ptr<T> monitor, MonitorSpec spec) {
    auto& ref = *monitor;
    monitors_.push_back(std::move(monitor));
    monitor_specs_.push_back(std::move(spec));
    return ref;
  }
  bool owns(const PopulationBase& population) const;
  void advance();  // one step, in the floating-point mode step() and run_steps() have set
  void advance_by_population(const StepContext& ctx);  // Schedule::ByPopulation
  bool quiet_for(Step steps) const;
  void relax(Step steps);
  void settle();

  PartitionConfig config_;
  TimeGrid time_;
  Step max_delay_steps_;
  RandomStream rng_;
  Step now_ = 0;
  Step last_spike_ = -(Step{1} << 62);  // the last step any population fired at
  bool learning_ = false;
  std::vector<std::unique_ptr<PopulationBase>> populations_;
  std::vector<std::unique_ptr<ProjectionBase>> projections_;
  std::vector<std::unique_ptr<Monitor>> monitors_;
  std::vector<std::vector<ProjectionBase*>> outgoing_;  // per population, its projections (ByPopulation)
  // What each was built from, in the same order (spec()).
  std::vector<PopulationSpec> population_specs_;
  std::vector<Wiring> wirings_;
  std::vector<MonitorSpec> monitor_specs_;
};

}  // namespace neuroshard
