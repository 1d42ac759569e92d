#include "neuroshard/ensemble/responses.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace neuroshard::ensemble {

NetworkSpec answering_spec(const ExpertConfig& config, const ExpertModel& model) {
  const ExpertModel answering = test_time_model(config, model);
  return expert_spec(config.shape(),
                     {.dt_ms = config.dt_ms, .seed = answering.seed, .key = answering.block * 8 + std::uint64_t(Pass::Query),
                      .max_delay_ms = config.max_delay_ms + 1.0, .flush_subnormals = true},
                     models::Dense{answering.weights, answering.delays_ms}, answering.theta_mv, ExpertDrive::Spikes,
                     false);
}

ExpertModel test_time_model(const ExpertConfig& config, const ExpertModel& model) {
  ExpertModel result = model;
  if (config.renormalise_after_training)
    for (Eigen::Index j = 0; j < result.weights.cols(); ++j) {
      const double sum = result.weights.col(j).cast<double>().sum();
      if (sum > 0) result.weights.col(j) = (result.weights.col(j).cast<double>() * (config.normalisation_total / sum)).cast<float>();
    }
  if (config.weights_at_test == WeightsAtTest::Standardised && result.weights.size() > 0) {
    // One offset and one scale for every neuron of every expert, so that drives compare across experts.
    const double inputs = double(result.weights.rows());
    const double offset = 3.0 / std::sqrt(inputs), scale = config.normalisation_total / (inputs * offset);
    for (Eigen::Index j = 0; j < result.weights.cols(); ++j) {
      Eigen::VectorXd w = result.weights.col(j).cast<double>();
      w.array() -= w.mean();
      const double norm = w.norm();
      w = norm > 0 ? Eigen::VectorXd(w / norm) : Eigen::VectorXd::Zero(w.size());
      result.weights.col(j) = ((w.array() + offset).max(0.0) * scale).cast<float>().matrix();
    }
  }
  if (config.theta_at_test == ThetaAtTest::Mean && !model.theta_mv.empty()) {
    const double mean = std::accumulate(model.theta_mv.begin(), model.theta_mv.end(), 0.0) /
                        static_cast<double>(model.theta_mv.size());
    std::fill(result.theta_mv.begin(), result.theta_mv.end(), static_cast<float>(mean));
  }
  if (config.theta_at_test == ThetaAtTest::Uniform)
    std::fill(result.theta_mv.begin(), result.theta_mv.end(), static_cast<float>(config.theta_test_mv));
  return result;
}

Responses respond(const ExpertConfig& config, const ExpertModel& model, std::span<const PlaceImage> images, Pass pass,
                  const ResponseProgress& progress) {
  if (presentation_steps(config, pass) >= kNoFirstSpike)
    fail_parameter("a presentation of {} steps is too long to record first spikes (at most {} steps)",
                   presentation_steps(config, pass), kNoFirstSpike - 1);
  ExpertNetwork network(config, test_time_model(config, model), pass);
  const auto rows = static_cast<Eigen::Index>(images.size()), cols = static_cast<Eigen::Index>(config.excitatory);
  Responses responses{SpikeCounts(rows, cols), FirstSpikeSteps(rows, cols)};
  constexpr std::uint32_t kMax = std::numeric_limits<std::uint16_t>::max();
  for (std::size_t q = 0; q < images.size(); ++q) {
    const auto spikes = network.present(images[q], false);
    const auto first = network.first_spikes();
    const auto row = static_cast<Eigen::Index>(q);
    for (std::size_t e = 0; e < spikes.size(); ++e) {
      const auto col = static_cast<Eigen::Index>(e);
      responses.counts(row, col) = static_cast<std::uint16_t>(std::min(spikes[e], kMax));
      responses.first_spikes(row, col) =
          first[e] == FirstSpikeMonitor::kNoSpike ? kNoFirstSpike : static_cast<std::uint16_t>(first[e]);
    }
    if (progress) progress(q + 1, images.size());
  }
  return responses;
}

}  // namespace neuroshard::ensemble
