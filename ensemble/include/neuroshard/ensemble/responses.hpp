#pragma once
// The record and query passes: a trained expert, learning off, is shown a sequence of images
// (state carried from one image to the next, as in the reference) and, per image, its excitatory
// spike counts and the step of each neuron's first spike are kept.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>

#include "neuroshard/ensemble/expert.hpp"

namespace neuroshard::ensemble {

using SpikeCounts = Eigen::Matrix<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // images x neurons

// images x neurons: the step of the neuron's first spike, counted from the start of the
// presentation (presentation_steps() bounds it), or kNoFirstSpike when it stayed silent.
using FirstSpikeSteps = Eigen::Matrix<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
inline constexpr std::uint16_t kNoFirstSpike = 0xFFFF;

struct Responses {
  SpikeCounts counts;
  FirstSpikeSteps first_spikes;
};

using ResponseProgress = std::function<void(std::size_t done, std::size_t total)>;

// Throws ParameterError when a presentation has kNoFirstSpike steps or more.
Responses respond(const ExpertConfig& config, const ExpertModel& model, std::span<const PlaceImage> images, Pass pass,
                    const ResponseProgress& progress = {});

// The model as it answers queries under the configuration's test-time variant (theta_at_test).
ExpertModel test_time_model(const ExpertConfig& config, const ExpertModel& model);

// The trained expert as it answers, for other simulators and chips (hw/, NIR files): its spec with
// the test-time variant applied, input spikes through the delayed synapses, learning frozen for
// good, at the training step.
NetworkSpec answering_spec(const ExpertConfig& config, const ExpertModel& model);

}  // namespace neuroshard::ensemble
