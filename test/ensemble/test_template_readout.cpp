// The experts' weights read as templates: scores are Pearson correlations worked out by hand on
// patterns whose correlations are known exactly (the left-half and top-half indicators of a
// 28 x 28 image are uncorrelated; a pattern and its complement correlate -1; an affine copy 1).
#include <gtest/gtest.h>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/template_readout.hpp"

namespace neuroshard::ensemble {
namespace {

constexpr Eigen::Index kPixels = kPlaceSide * kPlaceSide;

Eigen::VectorXf pattern(bool left_half) {
  Eigen::VectorXf v(kPixels);
  for (int r = 0; r < kPlaceSide; ++r)
    for (int c = 0; c < kPlaceSide; ++c) v(r * kPlaceSide + c) = (left_half ? c < kPlaceSide / 2 : r < kPlaceSide / 2) ? 1.0f : 0.0f;
  return v;
}
const Eigen::VectorXf kLeft = pattern(true), kTop = pattern(false);

PlaceImage image_of(const Eigen::VectorXf& v, float scale, float offset) {
  PlaceImage image{};
  for (Eigen::Index i = 0; i < kPixels; ++i) image[std::size_t(i)] = static_cast<std::uint8_t>(offset + scale * v(i));
  return image;
}

ExpertModel expert(std::size_t block, std::size_t first_place, std::size_t places, std::vector<Eigen::VectorXf> weights,
                   std::vector<std::int32_t> assignment) {
  ExpertModel e;
  e.block = block;
  e.first_place = first_place;
  e.places = places;
  e.weights.resize(kPixels, Eigen::Index(weights.size()));
  for (std::size_t n = 0; n < weights.size(); ++n) e.weights.col(Eigen::Index(n)) = weights[n];
  e.assignment = std::move(assignment);
  return e;
}

// Expert 0 covers places 10, 11: a left-half neuron for 10; a top-half and a right-half neuron for
// 11; an unassigned left-half neuron. Expert 1 covers 12, 13: an affine top-half neuron for 12,
// nothing for 13.
std::vector<ExpertModel> two_experts() {
  const Eigen::VectorXf right = Eigen::VectorXf::Ones(kPixels) - kLeft;
  return {expert(0, 10, 2, {0.2f * kLeft, 0.1f * kTop, 0.3f * right, 0.5f * kLeft}, {0, 1, 1, kUnassigned}),
          expert(1, 12, 2, {3.0f * kTop + Eigen::VectorXf::Constant(kPixels, 0.25f)}, {0})};
}

TEST(TemplateReadout, ScoresAreTheBestCorrelationOfAPlacesNeurons) {
  const std::vector<PlaceImage> queries{image_of(kLeft, 200, 20), image_of(kTop, 100, 0), image_of(kLeft, 0, 90)};
  const Eigen::MatrixXd s = template_scores(two_experts(), queries, 10, 4, 1);
  ASSERT_EQ(s.rows(), 3);
  ASSERT_EQ(s.cols(), 4);
  const double expected[3][4] = {
      {1, 0, 0, -1},  // left half: its own neuron; top (0) beats the complement (-1); no neuron at 13
      {0, 1, 1, -1},  // top half: both top-half neurons, whatever their scale and offset
      {0, 0, 0, -1},  // a constant image correlates with nothing
  };
  for (int q = 0; q < 3; ++q)
    for (int p = 0; p < 4; ++p) EXPECT_NEAR(s(q, p), expected[q][p], 1e-6) << "query " << q << ", place " << 10 + p;
}

TEST(TemplateReadout, TheScoredPlacesMayExtendBeyondTheExperts) {
  const std::vector<PlaceImage> queries{image_of(kTop, 100, 0)};
  const Eigen::MatrixXd s = template_scores(two_experts(), queries, 8, 8, 1);
  EXPECT_EQ(s(0, 0), -1.0);  // place 8: no expert
  EXPECT_NEAR(s(0, 3), 1.0, 1e-6);  // place 11
}

TEST(TemplateReadout, TheSameScoresForAnyNumberOfThreads) {
  std::vector<PlaceImage> queries;
  for (int q = 0; q < 7; ++q) queries.push_back(image_of(q % 2 ? kLeft : kTop, float(30 + 20 * q), float(q)));
  EXPECT_EQ(template_scores(two_experts(), queries, 10, 4, 1), template_scores(two_experts(), queries, 10, 4, 2));
}

TEST(TemplateReadout, InputVectorsScoreAsTheImagesTheyComeFrom) {
  // The queries' input vectors (here rates pixel / 4, as the experts see them) give the images'
  // scores: the correlation ignores scale and offset.
  std::vector<PlaceImage> queries;
  for (int q = 0; q < 5; ++q) queries.push_back(image_of(q % 2 ? kLeft : kTop, float(30 + 20 * q), float(q)));
  Eigen::MatrixXf rates(kPixels, Eigen::Index(queries.size()));
  for (std::size_t q = 0; q < queries.size(); ++q)
    for (Eigen::Index i = 0; i < kPixels; ++i) rates(i, Eigen::Index(q)) = float(queries[q][std::size_t(i)]) / 4.f;
  const Eigen::MatrixXd from_images = template_scores(two_experts(), queries, 10, 4, 1);
  const Eigen::MatrixXd from_inputs = template_scores_of_inputs(two_experts(), rates, 10, 4, 1);
  ASSERT_EQ(from_inputs.rows(), 5);
  ASSERT_EQ(from_inputs.cols(), 4);
  EXPECT_TRUE(from_inputs.isApprox(from_images, 1e-6)) << from_inputs << "\n" << from_images;
  // Inputs of another length than the experts' are refused, both lengths named.
  try {
    template_scores_of_inputs(two_experts(), Eigen::MatrixXf::Ones(2 * kPixels, 1), 10, 4, 1);
    FAIL() << "expected a ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("expert 0 has 784 inputs, the queries 1568"), std::string::npos) << e.what();
  }
}

TEST(TemplateReadout, RefusesAnExpertOutsideTheScoredPlaces) {
  const std::vector<PlaceImage> queries{image_of(kTop, 100, 0)};
  try {
    template_scores(two_experts(), queries, 10, 3, 1);
    FAIL() << "expected a ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("expert 1 covers places 12..13, outside the scored places 10..12"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace neuroshard::ensemble
