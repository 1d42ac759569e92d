#include "neuroshard/core/partition.hpp"

#include <algorithm>

#include "subnormal_flush.hpp"

namespace neuroshard {

void require_equal_sizes(std::string_view pattern, const ProjectionSite& site) {
  if (site.source.size() != site.target.size())
    fail_parameter("projection {} -> {}: {} needs populations of equal size, got {} and {}", site.source.name(),
                   site.target.name(), pattern, site.source.size(), site.target.size());
}

Partition::Partition(const PartitionConfig& config)
    : config_(config),
      time_(config.dt_ms),
      max_delay_steps_(time_.steps(config.max_delay_ms, "max_delay_ms")),
      rng_(config.seed, {config.key}) {}

Partition::Partition(const NetworkSpec& spec) : Partition(spec.partition) {
  spec.validate();
  for (const auto& population : spec.populations) add(population);
  for (const auto& projection : spec.projections)
    connect(population(projection.source), population(projection.target), projection.port, projection.wiring);
  for (const auto& m : spec.monitors) monitor(m);
}

PopulationBase& Partition::add(const PopulationSpec& spec) {
  for (auto& p : populations_)
    if (p->name() == spec.name) fail_parameter("population name '{}' is used twice", spec.name);
  auto population = spec.model.instantiate(spec.name, spec.size, time_.dt_ms());
  for (const auto& [variable, values] : spec.values) {
    if (values.size() != spec.size)
      fail_parameter("population '{}': {} values of '{}', expected one per neuron ({})", spec.name, values.size(),
                     variable, spec.size);
    const std::size_t v = population->variable_index(variable);
    for (std::size_t i = 0; i < values.size(); ++i) population->write(v, static_cast<Index>(i), values[i]);
  }
  population->require_history(static_cast<std::size_t>(max_delay_steps_) + 1);
  auto& ref = *population;
  populations_.push_back(std::move(population));
  outgoing_.emplace_back();
  population_specs_.push_back(spec);
  return ref;
}

ProjectionBase& Partition::connect(PopulationBase& source, PopulationBase& target, std::string_view port,
                                   const Wiring& wiring) {
  ProjectionSite site{source, target, port, time_, rng_};
  auto projection = wiring.build(site);
  auto& ref = *projection;
  adopt(std::move(projection), wiring);
  return ref;
}

std::size_t Partition::monitor(const MonitorSpec& m) {
  const auto& target = population(m.population);
  switch (m.kind) {
    case MonitorKind::SpikeCounts: monitor_spike_counts(target); break;
    case MonitorKind::FirstSpikes: monitor_first_spikes(target); break;
    case MonitorKind::Spikes: monitor_spikes(target); break;
    case MonitorKind::State: monitor_state(target, m.variable, m.neurons); break;
  }
  return monitors_.size() - 1;
}

Monitor& Partition::monitor(std::size_t index) const {
  if (index >= monitors_.size()) fail_parameter("partition has {} monitors, no monitor {}", monitors_.size(), index);
  return *monitors_[index];
}

NetworkSpec Partition::spec() const {
  NetworkSpec spec{.partition = config_};
  for (std::size_t p = 0; p < populations_.size(); ++p) {
    PopulationSpec population = population_specs_[p];
    for (const auto variable : population.model.learned()) {
      const std::size_t v = populations_[p]->variable_index(variable);
      std::vector<double> values(population.size);
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = populations_[p]->read(v, static_cast<Index>(i));
      population.set_values(std::string(variable), std::move(values));
    }
    spec.populations.push_back(std::move(population));
  }
  for (std::size_t j = 0; j < projections_.size(); ++j) {
    const auto& projection = *projections_[j];
    spec.projections.push_back(ProjectionSpec{projection.source().name(), projection.target().name(),
                                              projection.port(), wirings_[j].read_back(projection, time_)});
  }
  spec.monitors = monitor_specs_;
  return spec;
}

bool Partition::owns(const PopulationBase& population) const {
  return std::any_of(populations_.begin(), populations_.end(), [&](auto& p) { return p.get() == &population; });
}

void Partition::adopt(std::unique_ptr<ProjectionBase> projection, Wiring wiring) {
  if (!owns(projection->source()) || !owns(projection->target()))
    fail_parameter("projection {} -> {}: both populations must belong to this partition", projection->source().name(),
                   projection->target().name());
  if (projection->max_delay_steps() > max_delay_steps_)
    // {:g}: the delay as written (12 * 0.1 ms prints as 1.2, not 1.2000000000000002).
    fail_parameter("projection {} -> {}: delay of {:g} ms exceeds the spike queue length max_delay_ms = {} ms",
                   projection->source().name(), projection->target().name(),
                   time_.ms(projection->max_delay_steps()), config_.max_delay_ms);
  for (std::size_t p = 0; p < populations_.size(); ++p)
    if (populations_[p].get() == &projection->source()) outgoing_[p].push_back(projection.get());
  projections_.push_back(std::move(projection));
  wirings_.push_back(std::move(wiring));
}

SpikeCountMonitor& Partition::monitor_spike_counts(const PopulationBase& population) {
  return adopt_monitor(std::make_unique<SpikeCountMonitor>(population), MonitorSpec{MonitorKind::SpikeCounts, population.name()});
}
FirstSpikeMonitor& Partition::monitor_first_spikes(const PopulationBase& population) {
  return adopt_monitor(std::make_unique<FirstSpikeMonitor>(population), MonitorSpec{MonitorKind::FirstSpikes, population.name()});
}
SpikeRasterMonitor& Partition::monitor_spikes(const PopulationBase& population) {
  return adopt_monitor(std::make_unique<SpikeRasterMonitor>(population), MonitorSpec{MonitorKind::Spikes, population.name()});
}
StateTraceMonitor& Partition::monitor_state(const PopulationBase& population, std::string_view variable,
                                            std::vector<Index> neurons) {
  MonitorSpec spec{MonitorKind::State, population.name(), std::string(variable), neurons};
  return adopt_monitor(std::make_unique<StateTraceMonitor>(population, variable, std::move(neurons)), std::move(spec));
}

// step() and run_steps() set the thread's floating-point mode for the steps they run.
// Each ends by settling the projections, so that what is read between runs is current.
void Partition::step() {
  const detail::FlushSubnormals mode(config_.flush_subnormals);
  advance();
  settle();
}

void Partition::run_steps(Step steps) {
  const detail::FlushSubnormals mode(config_.flush_subnormals);
  for (Step s = 0; s < steps; ++s) advance();
  settle();
}

Step Partition::run_steps_relaxed(Step steps) {
  const detail::FlushSubnormals mode(config_.flush_subnormals);
  const Step end = now_ + steps;
  Step relaxed = 0;
  while (now_ < end) {
    if (quiet_for(end - now_)) {
      relaxed = end - now_;
      relax(relaxed);
      break;
    }
    for (const Step stop = std::min(end, now_ + kQuietCheckSteps); now_ < stop;) advance();
  }
  settle();
  return relaxed;
}

void Partition::settle() {
  for (auto& j : projections_) j->settle();
}

bool Partition::quiet_for(Step steps) const {
  if (last_spike_ >= now_ - max_delay_steps_) return false;  // a spike may still be in flight
  for (auto& m : monitors_)
    if (m->samples_every_step()) return false;
  for (auto& j : projections_)
    if (j->drives_without_spikes()) return false;
  const StepContext ctx{now_, time_.dt_ms(), learning_, nullptr};
  for (auto& p : populations_)
    if (!p->quiet(ctx, steps)) return false;
  return true;
}

// Advances `steps` quiet steps at once. Nothing fires in them, so the spike queues hold empty
// steps for them, as stepping would have stored.
void Partition::relax(Step steps) {
  const StepContext ctx{now_, time_.dt_ms(), learning_, &rng_};
  for (auto& p : populations_) {
    p->relax(ctx, steps);
    const Step depth = static_cast<Step>(p->history().depth());
    for (Step t = std::max(now_, now_ + steps - depth); t < now_ + steps; ++t) p->store_spikes(t);
  }
  now_ += steps;
}

// One step in the reference order: integrate, threshold, pre-synaptic delivery (including
// zero-delay spikes of this very step), post-synaptic effects, reset, then monitors.
void Partition::advance() {
  const StepContext ctx{now_, time_.dt_ms(), learning_, &rng_};
  if (config_.schedule == Schedule::ByPopulation) return advance_by_population(ctx);
  for (auto& p : populations_) p->integrate(ctx);
  for (auto& p : populations_) {
    p->threshold(ctx);
    p->store_spikes(now_);
    if (!p->spikes().empty()) last_spike_ = now_;
  }
  for (auto& j : projections_) j->deliver_pre(ctx);
  for (auto& j : projections_) j->deliver_post(ctx);
  for (auto& p : populations_) p->reset(ctx);
  for (auto& m : monitors_) m->record(ctx);
  ++now_;
}

// The same phases, with each population's pre-synaptic deliveries right after its threshold.
void Partition::advance_by_population(const StepContext& ctx) {
  for (std::size_t p = 0; p < populations_.size(); ++p) {
    auto& population = *populations_[p];
    population.integrate(ctx);
    population.threshold(ctx);
    population.store_spikes(now_);
    if (!population.spikes().empty()) last_spike_ = now_;
    for (auto* j : outgoing_[p]) j->deliver_pre(ctx);
  }
  for (auto& j : projections_) j->deliver_post(ctx);
  for (auto& p : populations_) p->reset(ctx);
  for (auto& m : monitors_) m->record(ctx);
  ++now_;
}

PopulationBase& Partition::population(std::string_view name) const {
  for (auto& p : populations_)
    if (p->name() == name) return *p;
  fail_parameter("partition has no population named '{}'", name);
}

std::uint64_t Partition::synaptic_events() const {
  std::uint64_t total = 0;
  for (auto& j : projections_) total += j->events();
  return total;
}

}  // namespace neuroshard
