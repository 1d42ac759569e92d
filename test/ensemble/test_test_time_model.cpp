// The test-time variants that transform a trained expert before it answers: renormalised input
// weights, the expert's mean theta, one uniform theta for every neuron. Each is checked on a
// hand-made expert; the trained expert itself is never changed, and every variant has its own
// configuration hash (recorded counts of one never serve another) but the training hash of the
// reference (the same trained experts serve them all).
#include <gtest/gtest.h>

#include "neuroshard/ensemble/responses.hpp"

namespace neuroshard::ensemble {
namespace {

ExpertConfig two_by_two() {
  ExpertConfig config;
  config.inputs = 2;
  config.excitatory = 2;
  config.normalisation_total = 6.0;
  return config;
}

ExpertModel hand_made() {
  ExpertModel model;
  model.weights.resize(2, 2);
  model.weights << 1.0f, 0.5f,  //
      2.0f, 0.5f;               // column sums 3 and 1
  model.delays_ms = Eigen::MatrixXf::Zero(2, 2);
  model.theta_mv = {30.0f, 36.0f};
  model.assignment = {0, 1};
  model.places = 2;
  return model;
}

TEST(TestTimeModel, TheReferenceAnswersWithTheTrainedExpertAsItIs) {
  const ExpertModel model = hand_made();
  const ExpertModel answering = test_time_model(two_by_two(), model);
  EXPECT_EQ(answering.weights, model.weights);
  EXPECT_EQ(answering.theta_mv, model.theta_mv);
}

TEST(TestTimeModel, RenormalisedWeightsSumToTheTotalPerNeuron) {
  ExpertConfig config = two_by_two();
  config.renormalise_after_training = true;
  const ExpertModel answering = test_time_model(config, hand_made());
  // Column 0 (sum 3) doubles, column 1 (sum 1) grows six times.
  EXPECT_FLOAT_EQ(answering.weights(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(answering.weights(1, 0), 4.0f);
  EXPECT_FLOAT_EQ(answering.weights(0, 1), 3.0f);
  EXPECT_FLOAT_EQ(answering.weights(1, 1), 3.0f);
  EXPECT_EQ(answering.theta_mv, hand_made().theta_mv);
}

TEST(TestTimeModel, MeanThetaGivesEveryNeuronTheExpertsMean) {
  ExpertConfig config = two_by_two();
  config.theta_at_test = ThetaAtTest::Mean;
  const ExpertModel answering = test_time_model(config, hand_made());
  EXPECT_EQ(answering.theta_mv, (std::vector<float>{33.0f, 33.0f}));
  EXPECT_EQ(answering.weights, hand_made().weights);
}

TEST(TestTimeModel, UniformThetaGivesEveryNeuronOfEveryExpertTheConfiguredValue) {
  ExpertConfig config = two_by_two();
  config.theta_at_test = ThetaAtTest::Uniform;
  config.theta_test_mv = 39.0;
  const ExpertModel model = hand_made();
  EXPECT_EQ(test_time_model(config, model).theta_mv, (std::vector<float>{39.0f, 39.0f}));
  ExpertModel other = hand_made();
  other.theta_mv = {10.0f, 50.0f};
  EXPECT_EQ(test_time_model(config, other).theta_mv, (std::vector<float>{39.0f, 39.0f}));
  EXPECT_EQ(model.theta_mv, (std::vector<float>{30.0f, 36.0f}));  // the trained expert is untouched
}

TEST(TestTimeModel, EveryVariantHasItsOwnHashButTheTrainingHashOfTheReference) {
  const ExpertConfig reference = two_by_two();
  ExpertConfig mean = reference, uniform = reference, other_value = reference;
  mean.theta_at_test = ThetaAtTest::Mean;
  uniform.theta_at_test = other_value.theta_at_test = ThetaAtTest::Uniform;
  uniform.theta_test_mv = 39.0;
  other_value.theta_test_mv = 41.0;
  for (const ExpertConfig* c : {&mean, &uniform, &other_value}) EXPECT_EQ(c->training_hash(), reference.training_hash());
  EXPECT_NE(uniform.hash(), reference.hash());
  EXPECT_NE(uniform.hash(), mean.hash());
  EXPECT_NE(uniform.hash(), other_value.hash());
  // The value only counts for the uniform variant: a stray one leaves the reference's hash alone.
  ExpertConfig stray = reference;
  stray.theta_test_mv = 39.0;
  EXPECT_EQ(stray.hash(), reference.hash());
  EXPECT_EQ(to_string(ThetaAtTest::Uniform), "uniform");
}

}  // namespace
}  // namespace neuroshard::ensemble
