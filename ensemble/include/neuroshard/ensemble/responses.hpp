#pragma once
// The record and query passes: a trained expert, learning off, is shown a sequence of images
// (state carried from one image to the next, as in the reference) and its excitatory spike
// counts per image are kept.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>

#include "neuroshard/ensemble/expert.hpp"

namespace neuroshard::ensemble {

using SpikeCounts = Eigen::Matrix<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // images x neurons

using ResponseProgress = std::function<void(std::size_t done, std::size_t total)>;

SpikeCounts respond(const ExpertConfig& config, const ExpertModel& model, std::span<const PlaceImage> images, Pass pass,
                    const ResponseProgress& progress = {});

// The model as it answers queries under the configuration's test-time variant (theta_at_test).
ExpertModel test_time_model(const ExpertConfig& config, const ExpertModel& model);

}  // namespace neuroshard::ensemble
