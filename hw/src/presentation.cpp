#include "neuroshard/hw/presentation.hpp"

#include <cmath>
#include <optional>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/core/monitor.hpp"
#include "neuroshard/core/random.hpp"

namespace neuroshard::hw {

std::vector<models::SpikeListSource::Spike> poisson_presentations(std::span<const std::vector<float>> rates,
                                                                  const PresentationSchedule& schedule, double dt_ms,
                                                                  std::uint64_t seed) {
  require_positive("dt_ms", dt_ms);
  RandomStream rng(seed, {0x9015});
  std::vector<models::SpikeListSource::Spike> spikes;
  const double period = schedule.image_ms + schedule.rest_ms;
  const auto image_steps = static_cast<std::int64_t>(std::llround(schedule.image_ms / dt_ms));
  for (std::size_t k = 0; k < rates.size(); ++k) {
    const double start = schedule.initial_rest_ms + double(k) * period;
    for (std::size_t i = 0; i < rates[k].size(); ++i) {
      const double p = rates[k][i] * dt_ms * 1e-3;
      if (!(p > 0)) continue;
      for (std::int64_t t = rng.geometric(p); t < image_steps; t += 1 + rng.geometric(p))
        spikes.push_back({start + double(t) * dt_ms, Index(i)});
    }
  }
  return spikes;
}

PresentationRun run_presentations(const NetworkSpec& form, std::span<const models::SpikeListSource::Spike> spikes,
                                  std::size_t presentations, const PresentationSchedule& schedule,
                                  const OperationCounting* counting) {
  NetworkSpec spec = form;
  spec.partition = {.dt_ms = form.partition.dt_ms, .seed = 0};
  PopulationSpec& input = spec.population("input");
  input.model = ModelSpec::of<models::SpikeListSource>(
      {std::vector<models::SpikeListSource::Spike>(spikes.begin(), spikes.end())});
  input.values.clear();
  spec.monitors.clear();
  const std::size_t counted = spec.monitor({MonitorKind::SpikeCounts, "exc"});
  Partition partition(spec);
  auto& counts = partition.monitor_as<SpikeCountMonitor>(counted);
  std::optional<OperationCounter> counter;
  if (counting)
    counter.emplace(partition, counting->graph, counting->allocation, counting->partition_index, counting->profile);

  const auto advance = [&](double ms) {
    const Step steps = partition.time().steps(ms);
    if (!counter) return partition.run_steps(steps);
    for (Step s = 0; s < steps; ++s) {
      partition.step();
      counter->record();
    }
  };
  PresentationRun run;
  advance(schedule.initial_rest_ms);
  for (std::size_t k = 0; k < presentations; ++k) {
    counts.restart();
    if (counter) counter->restart();
    advance(schedule.image_ms + schedule.rest_ms);
    run.excitatory_counts.emplace_back(counts.counts().begin(), counts.counts().end());
    if (counter) run.activity.push_back(counter->activity());
  }
  return run;
}

}  // namespace neuroshard::hw
