// Learning to tell places apart: two clearly different images (bright left half, bright right
// half) trained into one small expert end up with different neurons, and the trained expert,
// asked each image, answers with its own place. Checked for the reference's unsupervised rule and
// for place-labelled training, with spike-count and first-spike answers.
#include <gtest/gtest.h>

#include <set>

#include "neuroshard/ensemble/fusion.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/training.hpp"
#include "../support/two_places.hpp"

namespace neuroshard::ensemble {
namespace {

ExpertConfig config_for(TrainingRule rule) {
  ExpertConfig config;
  config.excitatory = 16;
  config.epochs = 8;
  config.assignment_epochs = 3;
  config.initial_rest_ms = 50;
  config.training_rule = rule;
  return config;
}

class PlaceLearning : public ::testing::TestWithParam<TrainingRule> {};

TEST_P(PlaceLearning, TwoDifferentImagesGetDifferentNeuronsAndAreToldApart) {
  const ExpertConfig config = config_for(GetParam());
  const std::vector<PlaceImage> images = test_support::bright_half_images();
  const ExpertModel model =
      train_expert(config, initial_expert(config, 5, 0, 0, 2), PlaceImages{std::span<const PlaceImage>(images)});
  std::set<std::int32_t> places_with_neurons;
  for (std::int32_t place : model.assignment)
    if (place != kUnassigned) places_with_neurons.insert(place);
  EXPECT_EQ(places_with_neurons, (std::set<std::int32_t>{0, 1})) << "each image has neurons of its own";
  // The weights follow the places: the neurons of place 0 weigh the left half more, on average,
  // and those of place 1 the right half.
  double lean[2] = {0, 0};
  for (std::size_t e = 0; e < model.assignment.size(); ++e) {
    if (model.assignment[e] == kUnassigned) continue;
    for (int r = 0; r < kPlaceSide; ++r)
      for (int c = 0; c < kPlaceSide; ++c)
        lean[model.assignment[e]] += (c < kPlaceSide / 2 ? 1.0 : -1.0) * model.weights(r * kPlaceSide + c, Eigen::Index(e));
  }
  EXPECT_GT(lean[0], 0.0);
  EXPECT_LT(lean[1], 0.0);

  const std::vector<std::uint32_t> no_activity(config.excitatory, 0);
  for (const FusionRule rule : {FusionRule::MeanCount, FusionRule::FirstSpike}) {
    ExpertConfig answering = config;
    if (rule == FusionRule::FirstSpike) {  // the recommended readout: uniform theta, mean drive
      answering.theta_at_test = ThetaAtTest::Uniform;
      answering.theta_test_mv = 20;
      answering.weights_at_test = WeightsAtTest::Standardised;
      answering.query.mode = QueryMode::MeanDrive;
      answering.query.dt_ms = 0.25;
    }
    const Responses responses = respond(answering, model, images, Pass::Query);
    ExpertAnswers answers{&model, &responses.counts, no_activity};
    if (rule == FusionRule::FirstSpike) {
      answers.first_spikes = &responses.first_spikes;
      answers.presentation_steps = static_cast<std::size_t>(presentation_steps(answering, Pass::Query));
    }
    const ExpertAnswers all[] = {answers};
    const FusedScores fused = fuse(all, 0, 2, 0, rule, 2);
    for (Eigen::Index q = 0; q < 2; ++q) {
      EXPECT_FALSE(fused.silent[std::size_t(q)]) << to_string(rule) << ", image " << q;
      EXPECT_GT(fused.scores(q, q), fused.scores(q, 1 - q)) << to_string(rule) << ", image " << q;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, PlaceLearning,
                         ::testing::Values(TrainingRule::Unsupervised, TrainingRule::PlaceLabelled),
                         [](const auto& info) { return std::string(to_string(info.param)) == "unsupervised" ? "Unsupervised" : "PlaceLabelled"; });

TEST(PlaceLabelledTraining, EveryNeuronBelongsToItsPlaceAndOnlyItsPlaceMadeItFire) {
  ExpertConfig config = config_for(TrainingRule::PlaceLabelled);
  const std::vector<PlaceImage> images = test_support::bright_half_images();
  const ExpertModel initial = initial_expert(config, 5, 0, 0, 2);
  const ExpertModel model = train_expert(config, initial, PlaceImages{std::span<const PlaceImage>(images)});
  for (std::size_t e = 0; e < config.excitatory; ++e) EXPECT_EQ(model.assignment[e], std::int32_t(e % 2)) << e;
  EXPECT_NE(config.training_hash(), config_for(TrainingRule::Unsupervised).training_hash());
  // Held neurons cannot fire: a network shown image 0 with only place 1's neurons allowed to fire
  // fires with place 1's neurons alone.
  ExpertNetwork network(config, initial, Pass::Train);
  std::vector<bool> may_fire(config.excitatory);
  for (std::size_t e = 0; e < config.excitatory; ++e) may_fire[e] = e % 2 == 1;
  const std::vector<float> theta_before = network.theta_mv();
  network.hold_thresholds(may_fire);
  const auto spikes = network.present(images[0], true);
  std::uint32_t allowed = 0;
  for (std::size_t e = 0; e < config.excitatory; ++e) {
    if (may_fire[e])
      allowed += spikes[e];
    else
      EXPECT_EQ(spikes[e], 0u) << "held neuron " << e;
  }
  EXPECT_GT(allowed, 0u);
  network.release_thresholds();
  const std::vector<float> theta_after = network.theta_mv();
  // Released, a held neuron has its own theta back, decayed as every neuron's theta decays.
  const double decay = double(theta_after[0]) / double(theta_before[0]);
  EXPECT_LT(decay, 1.0);
  EXPECT_GT(decay, 0.999);
  for (std::size_t e = 0; e < config.excitatory; ++e)
    if (!may_fire[e]) EXPECT_FLOAT_EQ(float(double(theta_after[e]) / double(theta_before[e])), float(decay)) << e;
}

}  // namespace
}  // namespace neuroshard::ensemble
