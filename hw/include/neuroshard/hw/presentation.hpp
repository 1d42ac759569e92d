#pragma once
// Presenting a sequence of inputs to one expert in any of its forms (a spec: expert_forms.hpp),
// as models/presentations.hpp does, optionally counting the operations of the fixed-point forms
// on their allocated cores while they run.
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/network_graph.hpp"
#include "neuroshard/hw/operation_counter.hpp"
#include "neuroshard/hw/resource_profile.hpp"
#include "neuroshard/models/presentations.hpp"

namespace neuroshard::hw {

using PresentationSchedule = models::PresentationSchedule;
using models::poisson_presentations;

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
                                  std::size_t presentations, const PresentationSchedule& schedule,
                                  const OperationCounting* counting = nullptr);

}  // namespace neuroshard::hw
