#pragma once
// How far each step of the hardware path moves an expert's output: the mapping (float
// conductance -> float current) and the quantisation (float current -> integer current),
// measured separately on the same input spikes, and, on programmable neurons, the quantisation
// alone (float conductance -> integer conductance), as agreement of excitatory spike counts. The
// noise floor is the reference against itself on another draw of the same input rates: two
// models closer than that differ less than two presentations of the same image do. With a
// label per neuron (the place it was assigned to), counts are also summed per label into place
// scores, whose best place is what a place-recognition system would answer.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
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
  double score_correlation = 0;         // Pearson over every (presentation, label) mean count; labels only
  double best_label_agreement = 0;      // presentations whose best label is the same; labels only
  std::uint64_t reference_spikes = 0, candidate_spikes = 0;
  nlohmann::json to_json() const;
};

// Compares two runs' counts (per presentation, per neuron); `labels` (one per neuron, >= 0, or
// empty) groups neurons into place scores: the mean count of the neurons with each label.
CountComparison compare_counts(std::string reference, const std::vector<std::vector<std::uint32_t>>& a,
                               std::string candidate, const std::vector<std::vector<std::uint32_t>>& b,
                               std::span<const std::int32_t> labels = {});

struct FidelityReport {
  std::size_t presentations = 0;
  CountComparison mapping;       // float conductance -> float current
  CountComparison quantisation;  // float current -> fixed current
  CountComparison end_to_end;    // float conductance -> fixed current
  CountComparison noise_floor;   // float conductance, another draw of the input spikes
  CountComparison current_noise_floor;  // float current, another draw: the scale of the quantisation effect
  // float conductance -> fixed conductance, with no mapping (programmable neurons only)
  std::optional<CountComparison> conductance_quantisation;
  nlohmann::json to_json() const;
  std::string to_table() const;
};

FidelityReport measure_fidelity(const ExpertForms& expert, std::span<const std::vector<float>> rates,
                                const PresentationSchedule& schedule = {}, std::uint64_t seed = 1,
                                std::span<const std::int32_t> labels = {});

}  // namespace neuroshard::hw
