#pragma once
// Training one expert by the reference protocol: every epoch presents the expert's places of each
// reference traverse in order (with learning), for `epochs` epochs; each excitatory neuron is then
// assigned the place at which it fired most over the last `assignment_epochs` epochs.
#include <Eigen/Core>
#include <functional>
#include <span>
#include <vector>

#include "neuroshard/ensemble/expert.hpp"

namespace neuroshard::ensemble {

// The images of the expert's places, one span per reference traverse (all of equal length).
using PlaceImages = std::vector<std::span<const PlaceImage>>;

// Called after every presentation with (presentations done, presentations in all).
using TrainingProgress = std::function<void(std::size_t, std::size_t)>;

ExpertModel train_expert(const ExpertConfig& config, ExpertModel initial, const PlaceImages& references,
                         const TrainingProgress& progress = {});

// Assignment from summed spike counts (places x neurons): the place of highest count, ties to the
// lower place, kUnassigned for a neuron that never fired.
std::vector<std::int32_t> assign_neurons(const Eigen::MatrixXd& counts);

}  // namespace neuroshard::ensemble
