// The similarity matrices as .npy: float32 scores that rank exactly as the doubles, silent queries
// as -inf, file names, and the files written.
#include "neuroshard/ensemble/similarity_files.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "../support/scratch_folder.hpp"
#include "neuroshard/ensemble/metrics.hpp"
#include "neuroshard/ensemble/npy_file.hpp"

namespace neuroshard::ensemble {
namespace {

float at(const SimilarityMatrix& s, std::size_t place, std::size_t query) { return s.values[place * s.queries + query]; }

TEST(SimilarityMatrix, IsPlacesByQueriesOfTheScores) {
  Eigen::MatrixXd scores(2, 3);  // queries x places
  scores << 0.5, -2.0, 3.0, 1.0, 0.0, 0.25;
  const SimilarityMatrix s = similarity_matrix(scores);
  ASSERT_EQ(s.places, 3u);
  ASSERT_EQ(s.queries, 2u);
  for (std::size_t p = 0; p < 3; ++p)
    for (std::size_t q = 0; q < 2; ++q) EXPECT_EQ(at(s, p, q), float(scores(Eigen::Index(q), Eigen::Index(p))));
}

TEST(SimilarityMatrix, ScoresThatRoundToOneFloatKeepTheirOrderAndTiesStayTies) {
  // Sums of fractions differ in their last double bits by the order of the additions: 0.1 + 0.2
  // is one double step above 0.3 (place 0 against places 1 and 2, which are equal), place 3 one
  // more step up; all four round to the same float.
  Eigen::MatrixXd scores(1, 4);
  const double a = 0.1 + 0.2, b = 0.3, c = std::nextafter(a, 1.0);
  scores << a, b, b, c;
  ASSERT_EQ(a, std::nextafter(b, 1.0));
  ASSERT_EQ(float(a), float(b));
  ASSERT_EQ(float(c), float(b));
  const SimilarityMatrix s = similarity_matrix(scores);
  EXPECT_EQ(at(s, 1, 0), at(s, 2, 0));
  EXPECT_EQ(at(s, 1, 0), float(b));
  EXPECT_GT(at(s, 0, 0), at(s, 1, 0));  // a > b
  EXPECT_GT(at(s, 3, 0), at(s, 0, 0));  // c > a
  EXPECT_EQ(at(s, 3, 0), std::nextafter(std::nextafter(float(b), 1.f), 1.f));
  EXPECT_EQ(s.moved, 2u);  // a and c
  EXPECT_EQ(s.largest_move, double(at(s, 3, 0)) - double(float(b)));
}

TEST(SimilarityMatrix, SilentQueriesAreMinusInfinityAndEvaluateAsSilent) {
  std::mt19937 random(3);
  std::uniform_int_distribution<int> count(0, 4);
  Eigen::MatrixXd scores(20, 9);
  for (Eigen::Index q = 0; q < 20; ++q)
    for (Eigen::Index p = 0; p < 9; ++p) scores(q, p) = count(random) / 3.0 + count(random) / 7.0;
  std::vector<bool> silent(20, false);
  silent[0] = silent[11] = true;
  const SimilarityMatrix s = similarity_matrix(scores, silent);
  for (std::size_t p = 0; p < 9; ++p) {
    EXPECT_EQ(at(s, p, 11), -std::numeric_limits<float>::infinity());
    EXPECT_TRUE(std::isfinite(at(s, p, 10)));
  }
  const GroundTruth truth = GroundTruth::index_aligned(20, 9, 1, -5);
  const Evaluation from_file = evaluate_similarity(s, truth);
  const Evaluation direct = evaluate(scores, truth, silent);
  EXPECT_EQ(from_file.silent, 2u);
  EXPECT_TRUE(same_answers(from_file, direct));
  EXPECT_EQ(from_file.pr_auc, direct.pr_auc);
  // Another query silent is another evaluation.
  silent[3] = true;
  EXPECT_FALSE(same_answers(evaluate_similarity(similarity_matrix(scores, silent), truth), direct));
}

TEST(SimilarityId, NamesMethodsForFiles) {
  EXPECT_EQ(similarity_id("sad"), "sad");
  EXPECT_EQ(similarity_id("ensemble-snn (regularised, uniform theta 25 mV) + sequence L=10"),
            "ensemble-snn-regularised-uniform-theta-25-mv-sequence-l-10");
  EXPECT_EQ(similarity_id("sad [reference summer/a.b]"), "sad-reference-summer-a.b");
  const std::string variants =
      "calibrated input gain, on-off inputs, standardised weights, uniform theta 25 mV, first-spike fusion, theta_h per "
      "recorded place, mean-drive answers";
  const std::string id = similarity_id("ensemble-snn (regularised, " + variants + ") + sequence L=10");
  EXPECT_LE(id.size(), 120u);
  EXPECT_EQ(id.rfind("ensemble-snn-regularised-calibrated-input-gain-", 0), 0u) << id;
  EXPECT_EQ(id.substr(id.size() - 32), "mean-drive-answers-sequence-l-10") << id;
  EXPECT_NE(similarity_id("ensemble-snn (regularised, " + variants + ") + sequence L=2"), id);
  EXPECT_NE(similarity_id("ensemble-snn (regularised, " + variants + "s) + sequence L=10"), id);
}

TEST(SimilarityFiles, WritesNpyFilesAndGivesClashingNamesTheirOwn) {
  const test_support::ScratchFolder scratch("similarity-files");
  SimilarityFiles files(scratch.path(), "_fixed");
  Eigen::MatrixXd scores = Eigen::MatrixXd::Constant(3, 5, 0.5);
  const SimilarityMatrix s = similarity_matrix(scores);
  EXPECT_EQ(files.write("sad (a)", s), "similarity_fixed/sad-a.npy");
  EXPECT_EQ(files.write("sad [a]", s), "similarity_fixed/sad-a-2.npy");
  EXPECT_EQ(files.write("sad (a)", s), "similarity_fixed/sad-a.npy");  // the same method, rewritten
  const auto header_and_data = std::filesystem::file_size(scratch.path() / "similarity_fixed" / "sad-a.npy");
  EXPECT_EQ(header_and_data, 128u + 5 * 3 * sizeof(float));
  const GroundTruth truth = GroundTruth::index_aligned(3, 5, 0, 1);
  EXPECT_EQ(files.write_ground_truth(ground_truth_name(2, 0), truth), "ground_truth_soft_fixed.npy");
  const GroundTruth back = GroundTruth::from_npy(scratch.path() / "ground_truth_soft_fixed.npy", 3, 5);
  for (std::size_t q = 0; q < 3; ++q) EXPECT_TRUE(back.matches(q, q + 1));
  remove_similarity_files(scratch.path(), "_fixed");
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "similarity_fixed"));
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "ground_truth_soft_fixed.npy"));
}

TEST(SimilarityFiles, GroundTruthNamesSayWhichTolerance) {
  EXPECT_EQ(ground_truth_name(2, 2), "ground_truth");
  EXPECT_EQ(ground_truth_name(0, 2), "ground_truth_strict");
  EXPECT_EQ(ground_truth_name(1, 0), "ground_truth_soft");
}

}  // namespace
}  // namespace neuroshard::ensemble
