#pragma once
// A partition is an isolated sub-network: its populations, projections, spike queues, random
// stream and monitors. It advances on its own, so partitions can run on any thread (or process)
// and give the same spikes. An ensemble expert is one partition.
#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "neuroshard/core/monitor.hpp"
#include "neuroshard/core/population.hpp"
#include "neuroshard/core/projection.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/core/time.hpp"

namespace neuroshard {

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
};

// What a connectivity description (models/connectivity.hpp) needs to build its projection.
struct ProjectionSite {
  PopulationBase& source;
  PopulationBase& target;
  std::string_view port;
  const TimeGrid& time;
  RandomStream& rng;
};

// Refuses a site whose two populations differ in size, naming both, for connectivity that pairs
// source i with target i (`pattern` names it in the message).
void require_equal_sizes(std::string_view pattern, const ProjectionSite& site);

template <class Spec, class... Rule>
concept ConnectivitySpec = requires(const Spec& spec, const ProjectionSite& site, Rule&&... rule) {
  { spec.build(site, std::forward<Rule>(rule)...) };
};

class Partition {
 public:
  explicit Partition(const PartitionConfig& config = {});
  Partition(const Partition&) = delete;
  Partition& operator=(const Partition&) = delete;

  const PartitionConfig& config() const { return config_; }
  const TimeGrid& time() const { return time_; }
  Step now() const { return now_; }
  RandomStream& rng() { return rng_; }
  Step max_delay_steps() const { return max_delay_steps_; }

  template <NeuronModel M>
  Population<M>& add_population(std::string name, std::size_t size, const typename M::Parameters& parameters = {}) {
    auto population = std::make_unique<Population<M>>(std::move(name), size, parameters, time_.dt_ms());
    auto& ref = *population;
    adopt(std::move(population));
    return ref;
  }

  // Connects source to target's input `port` as described by `spec` (Dense, Sparse, OneToOne,
  // AllToAllButSelf, ...), optionally with a plasticity rule.
  template <class Spec, class... Rule>
    requires ConnectivitySpec<Spec, Rule...>
  auto& connect(PopulationBase& source, PopulationBase& target, std::string_view port, const Spec& spec, Rule&&... rule) {
    ProjectionSite site{source, target, port, time_, rng_};
    auto projection = spec.build(site, std::forward<Rule>(rule)...);
    auto& ref = *projection;
    adopt(std::move(projection));
    return ref;
  }

  SpikeCountMonitor& monitor_spike_counts(const PopulationBase& population);
  FirstSpikeMonitor& monitor_first_spikes(const PopulationBase& population);
  SpikeRasterMonitor& monitor_spikes(const PopulationBase& population);
  StateTraceMonitor& monitor_state(const PopulationBase& population, std::string_view variable,
                                   std::vector<Index> neurons);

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
  const std::vector<std::unique_ptr<PopulationBase>>& populations() const { return populations_; }
  const std::vector<std::unique_ptr<ProjectionBase>>& projections() const { return projections_; }
  std::uint64_t synaptic_events() const;

 private:
  void adopt(std::unique_ptr<PopulationBase> population);
  void adopt(std::unique_ptr<ProjectionBase> projection);
  template <class T>
  T& adopt_monitor(std::unique_ptr<T> monitor) {
    auto& ref = *monitor;
    monitors_.push_back(std::move(monitor));
    return ref;
  }
  bool owns(const PopulationBase& population) const;
  void advance();  // one step, in the floating-point mode step() and run_steps() have set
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
};

}  // namespace neuroshard
