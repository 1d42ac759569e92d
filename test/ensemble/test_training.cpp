// Training one expert: the assignment rule (highest summed count, ties to the lower place, never
// fired means unassigned) on hand-made counts, and a small real training run that must be
// reproducible, learn, and refuse inconsistent inputs.
#include "neuroshard/ensemble/training.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/expert.hpp"
#include "../support/two_places.hpp"

namespace neuroshard::ensemble {
namespace {

TEST(AssignNeurons, HighestCountTiesToTheLowerPlaceNeverFiredUnassigned) {
  Eigen::MatrixXd counts(3, 6);  // places x neurons
  // neuron:  0    1    2    3    4    5
  counts << 0.0, 2.0, 7.0, 0.0, 1.0, 0.0,  // place 0
      0.0, 5.0, 7.0, 0.0, 0.0, 3.0,        // place 1
      0.0, 5.0, 7.0, 0.5, 0.0, 3.0;        // place 2
  EXPECT_EQ(assign_neurons(counts), (std::vector<std::int32_t>{kUnassigned, 1, 0, 2, 0, 1}));
}

TEST(AssignNeurons, NoPlacesOrNoSpikesLeaveEveryNeuronUnassigned) {
  EXPECT_EQ(assign_neurons(Eigen::MatrixXd::Zero(0, 3)), std::vector<std::int32_t>(3, kUnassigned));
  EXPECT_EQ(assign_neurons(Eigen::MatrixXd::Zero(4, 2)), std::vector<std::int32_t>(2, kUnassigned));
  EXPECT_TRUE(assign_neurons(Eigen::MatrixXd::Zero(4, 0)).empty());
}

// Two clearly different places: bright left half, bright right half.
PlaceImages two_places(std::vector<PlaceImage>& storage) {
  storage = test_support::bright_half_images();
  return {std::span<const PlaceImage>(storage)};
}

ExpertConfig small_config() {
  ExpertConfig config;
  config.excitatory = 8;
  config.epochs = 3;
  config.assignment_epochs = 2;
  config.initial_rest_ms = 50;
  return config;
}

TEST(TrainExpert, ReproducibleLearnsAndAssignsWithinItsPlaces) {
  const ExpertConfig config = small_config();
  std::vector<PlaceImage> images;
  const PlaceImages references = two_places(images);
  const ExpertModel initial = initial_expert(config, 11, 2, 40, 2);
  std::vector<std::size_t> reported;
  const ExpertModel a = train_expert(config, initial, references,
                                     [&](std::size_t done, std::size_t total) { reported.push_back(done * 100 + total); });
  const ExpertModel b = train_expert(config, initial, references);

  // One progress report per presentation: 3 epochs x 1 traverse x 2 places.
  ASSERT_EQ(reported.size(), 6u);
  EXPECT_EQ(reported.front(), 106u);
  EXPECT_EQ(reported.back(), 606u);

  EXPECT_EQ(a.block, 2u);
  EXPECT_EQ(a.first_place, 40u);
  EXPECT_EQ(a.places, 2u);
  EXPECT_EQ(a.config_hash, config.training_hash());
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.theta_mv, b.theta_mv);
  EXPECT_EQ(a.assignment, b.assignment);
  EXPECT_NE(a.weights, initial.weights);  // STDP changed the input weights
  ASSERT_EQ(a.assignment.size(), config.excitatory);
  std::size_t assigned = 0;
  for (std::size_t e = 0; e < a.assignment.size(); ++e) {
    const std::int32_t place = a.assignment[e];
    EXPECT_TRUE(place == kUnassigned || place == 0 || place == 1) << place;
    if (place != kUnassigned) {
      ++assigned;
      EXPECT_GT(a.theta_mv[e], initial.theta_mv[e]) << "an assigned neuron fired, so its threshold rose";
    }
  }
  EXPECT_GT(assigned, 0u);
}

TEST(InitialExpert, DrawsOneDelayPerSynapseOrPerInput) {
  ExpertConfig config = small_config();
  const ExpertModel per_synapse = initial_expert(config, 11, 2, 40, 2);
  config.input_delays = InputDelays::PerSource;
  const ExpertModel per_source = initial_expert(config, 11, 2, 40, 2);
  EXPECT_EQ(per_source.weights, per_synapse.weights);  // only the delays differ
  EXPECT_NE(per_source.config_hash, per_synapse.config_hash);
  std::size_t distinct_rows = 0;
  for (Eigen::Index i = 0; i < per_source.delays_ms.rows(); ++i) {
    EXPECT_EQ(per_source.delays_ms.row(i).minCoeff(), per_source.delays_ms.row(i).maxCoeff()) << "input " << i;
    EXPECT_GE(per_source.delays_ms(i, 0), 0.f);
    EXPECT_LT(per_source.delays_ms(i, 0), config.max_delay_ms);
    if (i > 0 && per_source.delays_ms(i, 0) != per_source.delays_ms(i - 1, 0)) ++distinct_rows;
    EXPECT_LT(per_synapse.delays_ms.row(i).minCoeff(), per_synapse.delays_ms.row(i).maxCoeff()) << "input " << i;
  }
  EXPECT_GT(distinct_rows, std::size_t(per_source.delays_ms.rows() / 2));
  // The network delivers the per-input delays as whole rows, the reference's synapse by synapse.
  EXPECT_TRUE(ExpertNetwork(config, per_source, Pass::Train).delivers_whole_rows());
  config.input_delays = InputDelays::PerSynapse;
  EXPECT_FALSE(ExpertNetwork(config, per_synapse, Pass::Train).delivers_whole_rows());
}

TEST(ExpertNetwork, ClosedFormRestsKeepTheStimulusAndItsLearning) {
  ExpertConfig stepped = small_config(), relaxed = small_config();
  relaxed.rest_integration = RestIntegration::ClosedForm;
  std::vector<PlaceImage> images;
  const PlaceImages references = two_places(images);
  const ExpertModel initial = initial_expert(stepped, 11, 2, 40, 2);
  ExpertNetwork a(stepped, initial, Pass::Train), b(relaxed, initial, Pass::Train);
  // Nothing fires in the quiet part of a rest, so the counts and the weights learned in a
  // presentation are the same; only the membranes' float rounding over the rest differs.
  const auto shown_a = a.present(references[0][0], true);
  const std::vector<std::uint32_t> counts_a(shown_a.begin(), shown_a.end());
  const auto shown_b = b.present(references[0][0], true);
  const std::vector<std::uint32_t> counts_b(shown_b.begin(), shown_b.end());
  EXPECT_GT(std::accumulate(counts_a.begin(), counts_a.end(), 0u), 0u);
  EXPECT_EQ(counts_b, counts_a);
  EXPECT_EQ(b.weights(), a.weights());
  EXPECT_NE(relaxed.training_hash(), stepped.training_hash());
}

TEST(TrainExpert, RefusesInconsistentInputs) {
  ExpertConfig config = small_config();
  std::vector<PlaceImage> images;
  const PlaceImages references = two_places(images);
  const ExpertModel initial = initial_expert(config, 1, 0, 0, 2);
  EXPECT_THROW(train_expert(config, initial, {}), ParameterError);
  const ExpertModel three_places = initial_expert(config, 1, 0, 0, 3);
  EXPECT_THROW(train_expert(config, three_places, references), ParameterError);
  config.assignment_epochs = 4;
  EXPECT_THROW(train_expert(config, initial, references), ParameterError);
  config.assignment_epochs = 1;
  config.epochs = 0;
  EXPECT_THROW(train_expert(config, initial, references), ParameterError);
  // A model made for another network size.
  ExpertConfig wider = small_config();
  wider.excitatory = 9;
  EXPECT_THROW(train_expert(wider, initial, references), ParameterError);
}

}  // namespace
}  // namespace neuroshard::ensemble
