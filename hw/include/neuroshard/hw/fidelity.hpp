#pragma once
// How far each step of the hardware path moves an expert's output: the mapping (float
// conductance -> float current) and the quantisation (float current -> integer current),
// measured separately on the same input spikes, as agreement of excitatory spike counts.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/hw/expert_builders.hpp"
#include "neuroshard/hw/presentation.hpp"

namespace neuroshard::hw {

struct CountComparison {
  std::string reference, candidate;
  double correlation = 0;               // Pearson, over every (presentation, neuron) count
  double mean_presentation_correlation = 0;
  double winner_agreement = 0;          // presentations whose most active neuron is the same
  std::uint64_t reference_spikes = 0, candidate_spikes = 0;
  nlohmann::json to_json() const;
};

// Compares two runs' counts (per presentation, per neuron).
CountComparison compare_counts(std::string reference, const std::vector<std::vector<std::uint32_t>>& a,
                               std::string candidate, const std::vector<std::vector<std::uint32_t>>& b);

struct FidelityReport {
  std::size_t presentations = 0;
  CountComparison mapping;       // float conductance -> float current
  CountComparison quantisation;  // float current -> fixed current
  CountComparison end_to_end;    // float conductance -> fixed current
  nlohmann::json to_json() const;
  std::string to_table() const;
};

FidelityReport measure_fidelity(const ExpertForms& expert, std::span<const std::vector<float>> rates,
                                const PresentationSchedule& schedule = {}, std::uint64_t seed = 1);

}  // namespace neuroshard::hw
