// The mean-drive query mode: a trained expert answers through the expected input drive, on the
// query step, each presentation from the same settled state (so an answer does not depend on the
// queries before it); training stays exact; the mode is part of the configuration's hash but not
// of the training hash, so the same trained experts serve both modes.
#include <gtest/gtest.h>

#include <string>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/training.hpp"
#include "../support/two_places.hpp"

namespace neuroshard::ensemble {
namespace {

std::vector<PlaceImage> two_places() { return test_support::bright_half_images(); }

ExpertConfig small_config(QueryMode mode) {
  ExpertConfig config;
  config.excitatory = 8;
  config.epochs = 3;
  config.assignment_epochs = 2;
  config.initial_rest_ms = 50;
  config.query.mode = mode;
  return config;
}

ExpertModel trained(const ExpertConfig& config, const std::vector<PlaceImage>& images) {
  return train_expert(config, initial_expert(config, 5, 0, 0, 2), PlaceImages{std::span<const PlaceImage>(images)});
}

TEST(MeanDrive, AnswersDoNotDependOnTheQueriesBefore) {
  const ExpertConfig config = small_config(QueryMode::MeanDrive);
  const auto images = two_places();
  const ExpertModel model = trained(config, images);
  const std::vector<PlaceImage> second_alone{images[1]};
  const Responses both = respond(config, model, images, Pass::Query);
  const Responses alone = respond(config, model, second_alone, Pass::Query);
  EXPECT_EQ(both.counts.row(1), alone.counts.row(0));
  EXPECT_EQ(both.first_spikes.row(1), alone.first_spikes.row(0));
  EXPECT_GT(both.counts.sum(), 0);  // bright images make the expert fire
  // Deterministic: the same images give the same counts, with no random input.
  EXPECT_EQ(respond(config, model, images, Pass::Query).counts, both.counts);
  EXPECT_EQ(respond(config, model, images, Pass::Record).counts, both.counts);
  EXPECT_EQ(respond(config, model, images, Pass::Record).first_spikes, both.first_spikes);
}

TEST(MeanDrive, SimulatesNoInputSpikeAndCannotLearn) {
  const ExpertConfig config = small_config(QueryMode::MeanDrive);
  const auto images = two_places();
  ExpertNetwork network(config, trained(config, images), Pass::Query);
  EXPECT_TRUE(network.mean_drive());
  network.present(images[0], false);
  EXPECT_EQ(network.synaptic_events(), 0u);
  try {
    network.present(images[0], true);
    FAIL() << "a mean-drive network accepted a learning presentation";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("mean-drive network has no plastic input synapses"), std::string::npos)
        << e.what();
  }
}

TEST(MeanDrive, TrainingStaysExactAndTrainedExpertsServeBothModes) {
  const ExpertConfig exact = small_config(QueryMode::Exact);
  const ExpertConfig mean_drive = small_config(QueryMode::MeanDrive);
  const auto images = two_places();
  ExpertNetwork training(mean_drive, initial_expert(mean_drive, 5, 0, 0, 2), Pass::Train);
  EXPECT_FALSE(training.mean_drive());
  training.present(images[0], true);
  EXPECT_GT(training.synaptic_events(), 0u);

  const ExpertModel a = trained(exact, images), b = trained(mean_drive, images);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(exact.training_hash(), mean_drive.training_hash());
  EXPECT_NE(exact.hash(), mean_drive.hash());  // recorded spike counts of one mode never serve the other
  ExpertConfig other_step = mean_drive;
  other_step.query.dt_ms = 0.25;
  EXPECT_NE(other_step.hash(), mean_drive.hash());
  // The exact mode's description is the one written before query modes existed.
  EXPECT_EQ(exact.describe().find("query"), std::string::npos);
}

// What first-spike fusion relies on: under the mean drive, with one threshold for every neuron,
// the neuron with the strongest drive fires first, and a stronger input brings its first spike
// forward.
TEST(MeanDrive, TheMostStronglyDrivenNeuronFiresFirst) {
  const ExpertConfig config = small_config(QueryMode::MeanDrive);
  ExpertModel model = initial_expert(config, 5, 0, 0, 2);
  for (Eigen::Index j = 0; j < model.weights.cols(); ++j)  // input weights sum to 47 .. 102
    model.weights.col(j).setConstant(0.06f + 0.01f * static_cast<float>(j));
  PlaceImage grey, bright;
  grey.fill(128);
  bright.fill(255);
  auto first_spikes = [&](const PlaceImage& image) {
    ExpertNetwork network(config, model, Pass::Query);
    network.present(image, false);
    const auto first = network.first_spikes();
    return std::vector<Step>(first.begin(), first.end());
  };
  const std::vector<Step> at_grey = first_spikes(grey), at_bright = first_spikes(bright);
  const Step strongest = at_grey.back();
  ASSERT_NE(strongest, FirstSpikeMonitor::kNoSpike);
  for (std::size_t j = 0; j + 1 < at_grey.size(); ++j) {
    if (at_grey[j] != FirstSpikeMonitor::kNoSpike) {
      EXPECT_GT(at_grey[j], strongest) << "neuron " << j;
    }
  }
  ASSERT_NE(at_bright.back(), FirstSpikeMonitor::kNoSpike);
  EXPECT_LT(at_bright.back(), strongest);
}

}  // namespace
}  // namespace neuroshard::ensemble
