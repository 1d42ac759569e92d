#pragma once
// Presenting a sequence of inputs to a network given as a spec, with the reference's timing: a
// rest, then for every input its image time and a rest (an input's counts include the rest after
// it; state carries over). The input spikes are drawn once, so every form of a network (float,
// fixed-point, ...) sees exactly the same spikes (rounded to its own step).
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/core/partition.hpp"
#include "neuroshard/models/spike_list_source.hpp"

namespace neuroshard::models {

struct PresentationSchedule {
  double initial_rest_ms = 500, image_ms = 350, rest_ms = 150;
};

// Poisson spikes for rates[k] (Hz, one per input) during image k, nothing during rests, at the
// resolution dt_ms (a Bernoulli draw per step, as Brian2's PoissonGroup).
std::vector<SpikeListSource::Spike> poisson_presentations(std::span<const std::vector<float>> rates,
                                                          const PresentationSchedule& schedule, double dt_ms,
                                                          std::uint64_t seed);

// What a caller watches while the inputs are presented (the hardware layer counts operations).
class PresentationObserver {
 public:
  virtual ~PresentationObserver() = default;
  virtual void built(Partition& partition) = 0;  // before the first step
  virtual void stepped() = 0;                   // after every step
  virtual void presentation_started() = 0;
  virtual void presentation_ended() = 0;
};

// Runs `network` (at its own step, seed 0) with its population `input` replaced by a spike list of
// `spikes`, and returns the spike counts of its population `counted` for each presentation.
std::vector<std::vector<std::uint32_t>> presentation_counts(const NetworkSpec& network,
                                                            std::span<const SpikeListSource::Spike> spikes,
                                                            std::size_t presentations,
                                                            const PresentationSchedule& schedule,
                                                            std::string_view input = "input",
                                                            std::string_view counted = "exc",
                                                            PresentationObserver* observer = nullptr);

}  // namespace neuroshard::models
