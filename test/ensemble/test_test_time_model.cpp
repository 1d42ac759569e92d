// The test-time variants that transform a trained expert before it answers: renormalised input
// weights, the expert's mean theta, one uniform theta for every neuron. Each is checked on a
// hand-made expert; the trained expert itself is never changed, and every variant has its own
// configuration hash (recorded counts of one never serve another) but the training hash of the
// reference (the same trained experts serve them all).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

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

// ---------------------------------------------------------------------------------------------
// Standardised weights: w'_j = max((w_j - mean) / |w_j - mean| + 3 / sqrt(n), 0) x total / (n x 3 / sqrt(n)).

constexpr Eigen::Index kInputs = 16;

ExpertConfig standardising(std::size_t neurons) {
  ExpertConfig config;
  config.inputs = kInputs;
  config.excitatory = neurons;
  config.normalisation_total = 78.0;
  config.weights_at_test = WeightsAtTest::Standardised;
  return config;
}

ExpertModel with_weights(const Eigen::MatrixXf& weights) {
  ExpertModel model;
  model.weights = weights;
  model.delays_ms = Eigen::MatrixXf::Zero(weights.rows(), weights.cols());
  model.theta_mv.assign(std::size_t(weights.cols()), 30.0f);
  model.assignment.assign(std::size_t(weights.cols()), 0);
  model.places = 1;
  return model;
}

// Weights spread moderately around their mean: no standardised weight falls below zero.
Eigen::VectorXf moderate(int variant) {
  Eigen::VectorXf w(kInputs);
  for (Eigen::Index i = 0; i < kInputs; ++i)
    w(i) = float(1.0 + 0.4 * std::sin(0.7 * double(i) * (variant + 1) + variant) + 0.1 * double((i * (variant + 3)) % 5));
  return w;
}

double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd ca = a.array() - a.mean(), cb = b.array() - b.mean();
  return ca.dot(cb) / (ca.norm() * cb.norm());
}

std::vector<std::size_t> ranking(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  return order;
}

TEST(TestTimeModel, StandardisedWeightsSumToTheTotalWhenNothingIsCut) {
  Eigen::MatrixXf weights(kInputs, 3);
  for (int j = 0; j < 3; ++j) weights.col(j) = moderate(j);
  const ExpertModel model = with_weights(weights);
  const ExpertModel answering = test_time_model(standardising(3), model);
  ASSERT_EQ(answering.weights.rows(), kInputs);
  ASSERT_EQ(answering.weights.cols(), 3);
  const double offset = 3.0 / std::sqrt(double(kInputs)), scale = 78.0 / (double(kInputs) * offset);
  for (Eigen::Index j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    EXPECT_GT(answering.weights.col(j).minCoeff(), 0.f);  // nothing cut
    EXPECT_NEAR(answering.weights.col(j).cast<double>().sum(), 78.0, 1e-4);
    // By hand: centred, unit length, lifted by the offset, scaled.
    const Eigen::VectorXd w = weights.col(j).cast<double>();
    const Eigen::VectorXd centred = w.array() - w.mean();
    const Eigen::VectorXd expected = (centred / centred.norm()).array() * scale + offset * scale;
    for (Eigen::Index i = 0; i < kInputs; ++i) EXPECT_NEAR(answering.weights(i, j), expected(i), 1e-5) << i;
  }
  EXPECT_EQ(answering.theta_mv, model.theta_mv);
  EXPECT_EQ(model.weights, weights);  // the trained expert is untouched
}

TEST(TestTimeModel, StandardisedWeightsCutNegativesAndIgnoreOffsetAndScale) {
  Eigen::MatrixXf weights(kInputs, 4);
  weights.col(0) = moderate(0);
  weights.col(1) = moderate(0) * 3.5f + Eigen::VectorXf::Constant(kInputs, 2.0f);  // same shape, other offset and scale
  // One input far below the others: its centred, unit-length weight is -0.97, below -3/sqrt(16).
  weights.col(2) = Eigen::VectorXf::Ones(kInputs);
  weights(5, 2) = 0.f;
  weights.col(3) = Eigen::VectorXf::Constant(kInputs, 0.7f);  // no shape at all: the offset alone
  const ExpertModel answering = test_time_model(standardising(4), with_weights(weights));
  EXPECT_GE(answering.weights.minCoeff(), 0.f);  // every column non-negative
  for (Eigen::Index i = 0; i < kInputs; ++i) EXPECT_NEAR(answering.weights(i, 1), answering.weights(i, 0), 1e-4) << i;
  EXPECT_EQ(answering.weights(5, 2), 0.f);
  for (Eigen::Index i = 0; i < kInputs; ++i) {
    if (i == 5) continue;
    EXPECT_GT(answering.weights(i, 2), 0.f) << i;
  }
  EXPECT_GT(answering.weights.col(2).cast<double>().sum(), 78.0);  // what was cut no longer offsets the rest
  for (Eigen::Index i = 0; i < kInputs; ++i) EXPECT_NEAR(answering.weights(i, 3), 78.0 / kInputs, 1e-5) << i;
}

TEST(TestTimeModel, StandardisedDrivesRankNeuronsAsTheCorrelationOfWeightsAndInput) {
  // Five neurons; neuron 4 has large, evenly spread weights with a faint pattern, which wins the
  // learned drive w.x without fitting the input best.
  constexpr int kNeurons = 5;
  Eigen::MatrixXf weights(kInputs, kNeurons);
  for (int j = 0; j < 4; ++j) weights.col(j) = moderate(j);
  weights.col(4) = Eigen::VectorXf::Constant(kInputs, 3.0f) + 0.05f * moderate(6);
  Eigen::VectorXd input(kInputs);
  for (Eigen::Index i = 0; i < kInputs; ++i) input(i) = 20.0 + 15.0 * std::sin(0.7 * double(i) + 0.3) + double(i % 3);
  const ExpertModel answering = test_time_model(standardising(kNeurons), with_weights(weights));
  ASSERT_GT(answering.weights.minCoeff(), 0.f);  // nothing cut
  std::vector<double> learned, standardised, correlation;
  for (Eigen::Index j = 0; j < kNeurons; ++j) {
    learned.push_back(weights.col(j).cast<double>().dot(input));
    standardised.push_back(answering.weights.col(j).cast<double>().dot(input));
    correlation.push_back(pearson(weights.col(j).cast<double>(), input));
  }
  EXPECT_EQ(ranking(standardised), ranking(correlation));
  EXPECT_NE(ranking(learned), ranking(correlation));  // the learned weights rank otherwise
}

TEST(TestTimeModel, StandardisedWeightsHaveTheirOwnHashButTheTrainingHashOfTheReference) {
  const ExpertConfig reference = two_by_two();
  ExpertConfig standardised = reference;
  standardised.weights_at_test = WeightsAtTest::Standardised;
  EXPECT_EQ(standardised.training_hash(), reference.training_hash());
  EXPECT_NE(standardised.hash(), reference.hash());
  EXPECT_NE(standardised.describe().find("weights_at_test=standardised"), std::string::npos);
  EXPECT_EQ(reference.describe().find("weights_at_test"), std::string::npos);
}

}  // namespace
}  // namespace neuroshard::ensemble
