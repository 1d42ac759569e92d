// Fusion of the experts' spike counts into place scores, against values worked out by hand: the
// mean count of the neurons assigned to a place, hyperactive neurons masked by theta_h (but still
// counted in the divisor), silent queries, places without an assigned neuron, and the offsets of
// experts inside the evaluated places.
#include "neuroshard/ensemble/fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {
namespace {

SpikeCounts counts_of(std::initializer_list<std::initializer_list<int>> rows) {
  SpikeCounts counts(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (int value : row) counts(r, c++) = static_cast<std::uint16_t>(value);
    ++r;
  }
  return counts;
}

ExpertModel expert_of(std::size_t block, std::size_t first_place, std::size_t places,
                      std::vector<std::int32_t> assignment) {
  ExpertModel model;
  model.block = block;
  model.first_place = first_place;
  model.places = places;
  model.assignment = std::move(assignment);
  return model;
}

// Two experts side by side. A covers places 0..2 with four neurons: two assigned to place 0, one
// to place 2, one never assigned (place 1 has no neuron at all). B covers places 3..4 with three
// neurons: two on its place 1 (global 4), one on its place 0 (global 3).
class TwoExperts : public ::testing::Test {
 protected:
  TwoExperts(std::size_t first = 0)
      : a_(expert_of(0, first, 3, {0, 0, 2, kUnassigned})), b_(expert_of(1, first + 3, 2, {1, 1, 0})) {}

  std::vector<ExpertAnswers> answers() const {
    return {{&a_, &a_queries_, a_activity_}, {&b_, &b_queries_, b_activity_}};
  }

  ExpertModel a_, b_;
  //                                  q0            q1            q2 (no spike anywhere)
  SpikeCounts a_queries_ = counts_of({{2, 4, 0, 0}, {0, 0, 3, 7}, {0, 0, 0, 0}});
  SpikeCounts b_queries_ = counts_of({{0, 0, 0}, {1, 6, 0}, {0, 0, 0}});
  std::vector<std::uint32_t> a_activity_{1, 5, 2, 0};
  std::vector<std::uint32_t> b_activity_{0, 4, 1};
};

void expect_row(const Eigen::MatrixXd& scores, Eigen::Index row, std::vector<double> expected) {
  ASSERT_EQ(scores.cols(), static_cast<Eigen::Index>(expected.size()));
  for (Eigen::Index p = 0; p < scores.cols(); ++p)
    EXPECT_DOUBLE_EQ(scores(row, p), expected[static_cast<std::size_t>(p)]) << "query " << row << ", place " << p;
}

TEST_F(TwoExperts, MeanCountOfTheAssignedNeurons) {
  const FusedScores fused = fuse(answers(), 0, 5, 0);
  ASSERT_EQ(fused.scores.rows(), 3);
  // q0: place 0 gets (2 + 4) / 2 assigned neurons.
  expect_row(fused.scores, 0, {3.0, 0.0, 0.0, 0.0, 0.0});
  // q1: place 2 gets 3 / 1; the unassigned neuron's 7 spikes count nowhere; place 4 gets (1 + 6) / 2.
  expect_row(fused.scores, 1, {0.0, 0.0, 3.0, 0.0, 3.5});
  expect_row(fused.scores, 2, {0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(fused.silent, (std::vector<bool>{false, false, true}));
}

TEST_F(TwoExperts, HyperactiveNeuronsAreMaskedButStillDivide) {
  // theta_h = 5 masks A's neuron 1 (active at 5 places): place 0 gets 2 / 2, not 2 / 1.
  FusedScores fused = fuse(answers(), 0, 5, 5);
  expect_row(fused.scores, 0, {1.0, 0.0, 0.0, 0.0, 0.0});
  expect_row(fused.scores, 1, {0.0, 0.0, 3.0, 0.0, 3.5});
  // theta_h = 4 masks B's neuron 1 too: place 4 gets 1 / 2.
  fused = fuse(answers(), 0, 5, 4);
  expect_row(fused.scores, 1, {0.0, 0.0, 3.0, 0.0, 0.5});
  // theta_h = 1 masks every neuron that fired at any recorded place: only B's neuron 0 is left.
  // A query whose spikes all come from masked neurons scores 0 everywhere but is not silent.
  fused = fuse(answers(), 0, 5, 1);
  expect_row(fused.scores, 0, {0.0, 0.0, 0.0, 0.0, 0.0});
  expect_row(fused.scores, 1, {0.0, 0.0, 0.0, 0.0, 0.5});
  EXPECT_EQ(fused.silent, (std::vector<bool>{false, false, true}));
}

TEST_F(TwoExperts, ThetaHZeroKeepsEveryNeuronAndLargeThetaHMasksNone) {
  const FusedScores kept = fuse(answers(), 0, 5, 0), loose = fuse(answers(), 0, 5, 6);
  EXPECT_EQ(kept.scores, loose.scores);
}

class ShiftedExperts : public TwoExperts {
 protected:
  ShiftedExperts() : TwoExperts(500) {}
};

TEST_F(ShiftedExperts, PlacesAreCountedFromTheFirstEvaluatedPlace) {
  const FusedScores fused = fuse(answers(), 500, 5, 0);
  expect_row(fused.scores, 1, {0.0, 0.0, 3.0, 0.0, 3.5});
  // A wider window puts the same scores further right.
  const FusedScores wider = fuse(answers(), 498, 8, 0);
  expect_row(wider.scores, 1, {0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 3.5, 0.0});
}

TEST_F(ShiftedExperts, AnExpertOutsideTheEvaluatedPlacesIsRefused) {
  EXPECT_THROW(fuse(answers(), 501, 5, 0), ParameterError);
  EXPECT_THROW(fuse(answers(), 500, 4, 0), ParameterError);
}

TEST_F(TwoExperts, PerExpertNormalisedScoresSumToOnePerExpert) {
  const FusedScores fused = fuse(answers(), 0, 5, 0, FusionRule::PerExpertNormalised);
  expect_row(fused.scores, 0, {1.0, 0.0, 0.0, 0.0, 0.0});
  expect_row(fused.scores, 1, {0.0, 0.0, 1.0, 0.0, 1.0});
  EXPECT_EQ(fused.silent, (std::vector<bool>{false, false, true}));
}

TEST_F(TwoExperts, InverseActivityWeightsEachCount) {
  const std::size_t recorded = 9;
  const FusedScores fused = fuse(answers(), 0, 5, 0, FusionRule::InverseActivity, recorded);
  auto w = [&](double activity) { return std::log((recorded + 1.0) / (activity + 1.0)); };
  expect_row(fused.scores, 0, {(2 * w(1) + 4 * w(5)) / 2, 0.0, 0.0, 0.0, 0.0});
  expect_row(fused.scores, 1, {0.0, 0.0, 3 * w(2), 0.0, (1 * w(0) + 6 * w(4)) / 2});
  EXPECT_THROW(fuse(answers(), 0, 5, 0, FusionRule::InverseActivity, 0), ParameterError);
}

// First spikes of the same queries, in steps of a 100-step presentation (N: no spike).
constexpr int N = kNoFirstSpike;
class TwoExpertsWithFirstSpikes : public TwoExperts {
 protected:
  std::vector<ExpertAnswers> answers() const {
    std::vector<ExpertAnswers> all = TwoExperts::answers();
    all[0].first_spikes = &a_first_;
    all[1].first_spikes = &b_first_;
    for (ExpertAnswers& a : all) a.presentation_steps = 100;
    return all;
  }
  FirstSpikeSteps a_first_ = counts_of({{30, 12, N, N}, {N, N, 40, 5}, {N, N, N, N}});
  FirstSpikeSteps b_first_ = counts_of({{N, N, N}, {20, 50, N}, {N, N, N}});
};

TEST_F(TwoExpertsWithFirstSpikes, APlaceScoresTheStepsLeftAfterItsEarliestFirstSpike) {
  const FusedScores fused = fuse(answers(), 0, 5, 0, FusionRule::FirstSpike);
  // q0: place 0's neurons first fire at steps 30 and 12: (100 - 12) / 100, plus its per-expert-
  // normalised count (all of A's) / 200.
  expect_row(fused.scores, 0, {0.88 + 1.0 / 200, 0.0, 0.0, 0.0, 0.0});
  // q1: the unassigned neuron fired first (step 5) but speaks for no place; place 2 at step 40,
  // place 4 (B's neurons at 20 and 50) at step 20.
  expect_row(fused.scores, 1, {0.0, 0.0, 0.60 + 1.0 / 200, 0.0, 0.80 + 1.0 / 200});
  expect_row(fused.scores, 2, {0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(fused.silent, (std::vector<bool>{false, false, true}));
}

TEST_F(TwoExpertsWithFirstSpikes, HyperactiveNeuronsSayNothingAboutTheFirstSpike) {
  // theta_h = 5 masks A's neuron 1, the one that fired at step 12: place 0 now scores step 30.
  const FusedScores fused = fuse(answers(), 0, 5, 5, FusionRule::FirstSpike);
  expect_row(fused.scores, 0, {0.70 + 1.0 / 200, 0.0, 0.0, 0.0, 0.0});
}

TEST(FirstSpikeFusion, CountsOrderPlacesWhoseFirstSpikesShareAStep) {
  const ExpertModel c = expert_of(0, 0, 2, {0, 1});
  const SpikeCounts counts = counts_of({{3, 1}});
  const FirstSpikeSteps first = counts_of({{10, 10}});
  const std::vector<std::uint32_t> activity{0, 0};
  const ExpertAnswers answers[] = {{&c, &counts, activity, &first, 100}};
  const FusedScores fused = fuse(answers, 0, 2, 0, FusionRule::FirstSpike);
  expect_row(fused.scores, 0, {0.90 + 0.75 / 200, 0.90 + 0.25 / 200});
}

TEST_F(TwoExperts, FirstSpikeFusionNeedsTheFirstSpikes) {
  EXPECT_THROW(fuse(answers(), 0, 5, 0, FusionRule::FirstSpike), ParameterError);
}

TEST_F(TwoExperts, MismatchedInputsAreRefused) {
  EXPECT_THROW(fuse({}, 0, 5, 0), ParameterError);
  SpikeCounts fewer = counts_of({{1, 0, 0}});
  std::vector<ExpertAnswers> wrong_rows = answers();
  wrong_rows[1].queries = &fewer;
  EXPECT_THROW(fuse(wrong_rows, 0, 5, 0), ParameterError);
  std::vector<std::uint32_t> short_activity{0, 1};
  std::vector<ExpertAnswers> wrong_activity = answers();
  wrong_activity[1].activity = short_activity;
  EXPECT_THROW(fuse(wrong_activity, 0, 5, 0), ParameterError);
}

TEST(PlaceActivity, CountsTheImagesAtWhichEachNeuronFired) {
  const SpikeCounts record = counts_of({{0, 2, 1, 0}, {0, 0, 5, 0}, {3, 1, 1, 0}});
  EXPECT_EQ(place_activity(record), (std::vector<std::uint32_t>{1, 2, 3, 0}));
}

TEST(FusionRuleNames, AreTheConfigurationSpellings) {
  EXPECT_EQ(to_string(FusionRule::MeanCount), "mean-count");
  EXPECT_EQ(to_string(FusionRule::InverseActivity), "inverse-activity");
  EXPECT_EQ(to_string(FusionRule::PerExpertNormalised), "per-expert-normalised");
  EXPECT_EQ(to_string(FusionRule::FirstSpike), "first-spike");
}

}  // namespace
}  // namespace neuroshard::ensemble
