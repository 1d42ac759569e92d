#pragma once
// Presenting a sequence of inputs to one expert in any of its forms (a spec: expert_forms.hpp), with the reference's
// timing: a rest, then for every input its image time and a rest (an input's counts include
// the rest after it; state carries over). The input spikes are drawn once, so every form sees
// exactly the same spikes (rounded to its own step).
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/network_graph.hpp"
#include "neuroshard/hw/operation_counter.hpp"
#include "neuroshard/hw/resource_profile.hpp"
#include "neuroshard/models/spike_list_source.hpp"

namespace neuroshard::hw {

struct PresentationSchedule {
  double initial_rest_ms = 500, image_ms = 350, rest_ms = 150;
};

// Poisson spikes for rates[k] (Hz, one per input) during image k, nothing during rests, at the
// resolution dt_ms (a Bernoulli draw per step, as Brian2's PoissonGroup).
std::vector<models::SpikeListSource::Spike> poisson_presentations(std::span<const std::vector<float>> rates,
                                                                  const PresentationSchedule& schedule, double dt_ms,
                                                                  std::uint64_t seed);

// Counting operations on the allocated cores while presenting (fixed-point runs).
struct OperationCounting {
  const NetworkGraph& graph;
  const Allocation& allocation;
  std::size_t partition_index;
  const ResourceProfile& profile;
};

struct PresentationRun {
  std::vector<std::vector<std::uint32_t>> excitatory_counts;  // per presentation, per neuron
  std::vector<ActivityRecord> activity;                       // per presentation, when counting
};

// `form` is one form of an expert (ExpertForms::spec): its "input" population becomes a spike list
// of `spikes`, and the spikes of its "exc" population are counted.
PresentationRun run_presentations(const NetworkSpec& form, std::span<const models::SpikeListSource::Spike> spikes,
                                  std::size_t presentations,
                                  const PresentationSchedule& schedule, const OperationCounting* counting = nullptr);

}  // namespace neuroshard::hw
