#include "neuroshard/ensemble/training.hpp"

namespace neuroshard::ensemble {

std::vector<std::int32_t> assign_neurons(const Eigen::MatrixXd& counts) {
  std::vector<std::int32_t> assignment(static_cast<std::size_t>(counts.cols()), kUnassigned);
  for (Eigen::Index e = 0; e < counts.cols(); ++e) {
    double best = 0.0;
    for (Eigen::Index place = 0; place < counts.rows(); ++place)
      if (counts(place, e) > best) {
        best = counts(place, e);
        assignment[static_cast<std::size_t>(e)] = static_cast<std::int32_t>(place);
      }
  }
  return assignment;
}

ExpertModel train_expert(const ExpertConfig& config, ExpertModel model, const PlaceImages& references,
                         const TrainingProgress& progress) {
  if (references.empty()) fail_parameter("training expert {}: no reference traverse", model.block);
  for (const auto& traverse : references)
    if (traverse.size() != model.places)
      fail_parameter("training expert {}: a reference traverse holds {} of its places, expected {}", model.block,
                     traverse.size(), model.places);
  if (config.epochs < 1) fail_parameter("epochs must be >= 1, got {}", config.epochs);
  if (config.assignment_epochs < 1 || config.assignment_epochs > config.epochs)
    fail_parameter("assignment_epochs must be in [1, epochs = {}], got {}", config.epochs, config.assignment_epochs);

  ExpertNetwork network(config, model, Pass::Train);
  const bool labelled = config.training_rule == TrainingRule::PlaceLabelled;
  const auto own_place = [&](std::size_t neuron) { return neuron % model.places; };
  std::vector<bool> may_fire(config.excitatory);
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(model.places),
                                                 static_cast<Eigen::Index>(config.excitatory));
  const std::size_t total = static_cast<std::size_t>(config.epochs) * references.size() * model.places;
  std::size_t done = 0;
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    const bool counted = epoch >= config.epochs - config.assignment_epochs;
    for (const auto& traverse : references)
      for (std::size_t place = 0; place < model.places; ++place) {
        if (labelled) {
          for (std::size_t e = 0; e < config.excitatory; ++e) may_fire[e] = own_place(e) == place;
          network.hold_thresholds(may_fire);
        }
        const auto spikes = network.present(traverse[place], true);
        if (counted)
          for (std::size_t e = 0; e < spikes.size(); ++e)
            counts(static_cast<Eigen::Index>(place), static_cast<Eigen::Index>(e)) += spikes[e];
        if (progress) progress(++done, total);
      }
  }
  network.release_thresholds();
  model.weights = network.weights();
  model.theta_mv = network.theta_mv();
  model.assignment = assign_neurons(counts);
  if (labelled)
    for (std::size_t e = 0; e < config.excitatory; ++e) model.assignment[e] = static_cast<std::int32_t>(own_place(e));
  return model;
}

}  // namespace neuroshard::ensemble
