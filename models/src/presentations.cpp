#include "neuroshard/models/presentations.hpp"

#include <cmath>

#include "neuroshard/core/monitor.hpp"
#include "neuroshard/core/random.hpp"

namespace neuroshard::models {

std::vector<SpikeListSource::Spike> poisson_presentations(std::span<const std::vector<float>> rates,
                                                          const PresentationSchedule& schedule, double dt_ms,
                                                          std::uint64_t seed) {
  require_positive("dt_ms", dt_ms);
  RandomStream rng(seed, {0x9015});
  std::vector<SpikeListSource::Spike> spikes;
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

std::vector<std::vector<std::uint32_t>> presentation_counts(const NetworkSpec& network,
                                                            std::span<const SpikeListSource::Spike> spikes,
                                                            std::size_t presentations,
                                                            const PresentationSchedule& schedule,
                                                            std::string_view input, std::string_view counted,
                                                            PresentationObserver* observer) {
  NetworkSpec spec = network;
  spec.partition = {.dt_ms = network.partition.dt_ms, .seed = 0};
  PopulationSpec& source = spec.population(input);
  source.model = ModelSpec::of<SpikeListSource>({std::vector<SpikeListSource::Spike>(spikes.begin(), spikes.end())});
  source.values.clear();
  spec.monitors.clear();
  const std::size_t monitor = spec.monitor({MonitorKind::SpikeCounts, std::string(counted)});
  Partition partition(spec);
  auto& counts = partition.monitor_as<SpikeCountMonitor>(monitor);
  if (observer) observer->built(partition);

  const auto advance = [&](double ms) {
    const Step steps = partition.time().steps(ms);
    if (!observer) return partition.run_steps(steps);
    for (Step s = 0; s < steps; ++s) {
      partition.step();
      observer->stepped();
    }
  };
  std::vector<std::vector<std::uint32_t>> per_presentation;
  advance(schedule.initial_rest_ms);
  for (std::size_t k = 0; k < presentations; ++k) {
    counts.restart();
    if (observer) observer->presentation_started();
    advance(schedule.image_ms + schedule.rest_ms);
    per_presentation.emplace_back(counts.counts().begin(), counts.counts().end());
    if (observer) observer->presentation_ended();
  }
  return per_presentation;
}

}  // namespace neuroshard::models
