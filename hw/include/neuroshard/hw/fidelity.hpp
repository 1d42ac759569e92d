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

#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/presentation.hpp"

namespace neuroshard::hw {

// Pearson's r is undefined where either side's counts are all equal (a silent model, for one),
// and a silent side has no most active neuron: such figures are empty (null in JSON, "n/a" in
// the table), never 1, so two silent models do not score perfect fidelity.
struct CountComparison {
  std::string reference, candidate;
  std::size_t presentations = 0;
  std::optional<double> correlation;                    // Pearson, over every (presentation, neuron) count
  std::optional<double> mean_presentation_correlation;  // over the presentations where r is defined
  std::size_t uncorrelated_presentations = 0;  // left out of that mean: one side's counts all equal there
  std::size_t silent_presentations = 0;        // no spike on either side: left out of both agreements
  // Of the other presentations, those whose most active neuron (ties: the lowest index; a silent
  // side has none) is the same on both sides.
  std::optional<double> winner_agreement;
  std::optional<double> score_correlation;     // Pearson over every (presentation, label) mean count; labels only
  std::optional<double> best_label_agreement;  // as winner_agreement, for the best label; labels only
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
