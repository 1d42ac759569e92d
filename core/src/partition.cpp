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

bool Partition::owns(const PopulationBase& population) const {
  return std::any_of(populations_.begin(), populations_.end(), [&](auto& p) { return p.get() == &population; });
}

void Partition::adopt(std::unique_ptr<PopulationBase> population) {
  for (auto& p : populations_)
    if (p->name() == population->name()) fail_parameter("population name '{}' is used twice", population->name());
  population->require_history(static_cast<std::size_t>(max_delay_steps_) + 1);
  populations_.push_back(std::move(population));
}

void Partition::adopt(std::unique_ptr<ProjectionBase> projection) {
  if (!owns(projection->source()) || !owns(projection->target()))
    fail_parameter("projection {} -> {}: both populations must belong to this partition", projection->source().name(),
                   projection->target().name());
  if (projection->max_delay_steps() > max_delay_steps_)
    // {:g}: the delay as written (12 * 0.1 ms prints as 1.2, not 1.2000000000000002).
    fail_parameter("projection {} -> {}: delay of {:g} ms exceeds the spike queue length max_delay_ms = {} ms",
                   projection->source().name(), projection->target().name(),
                   time_.ms(projection->max_delay_steps()), config_.max_delay_ms);
  projections_.push_back(std::move(projection));
}

SpikeCountMonitor& Partition::monitor_spike_counts(const PopulationBase& population) {
  return adopt_monitor(std::make_unique<SpikeCountMonitor>(population));
}
FirstSpikeMonitor& Partition::monitor_first_spikes(const PopulationBase& population) {
  return adopt_monitor(std::make_unique<FirstSpikeMonitor>(population));
}
SpikeRasterMonitor& Partition::monitor_spikes(const PopulationBase& population) {
  return adopt_monitor(std::make_unique<SpikeRasterMonitor>(population));
}
StateTraceMonitor& Partition::monitor_state(const PopulationBase& population, std::string_view variable,
                                            std::vector<Index> neurons) {
  return adopt_monitor(std::make_unique<StateTraceMonitor>(population, variable, std::move(neurons)));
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
