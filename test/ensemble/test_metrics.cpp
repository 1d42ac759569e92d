// Metrics on small score matrices whose answers are worked out by hand in the comments.
#include "neuroshard/ensemble/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {
namespace {

constexpr double kEpsilon = 1e-12;
const double kMinusInfinity = -std::numeric_limits<double>::infinity();

// Five queries, six places; query q was taken at place q (tolerance 0). Query 4 is silent.
//   q0: best p0 (0.9)                      -> correct, confidence 0.9, correct place ranked 0
//   q1: best p0 = p2 (0.5), tie -> p0      -> wrong,   confidence 0.5, p1 ranked 2 (after p0, p2)
//   q2: best p2 = p3 (0.6), tie -> p2      -> correct, confidence 0.6, ranked 0
//   q3: best p5 (0.8)                      -> wrong,   confidence 0.8, p3 (0.1) ranked 5:
//       after p5 0.8, p0 0.7, p4 0.2, and p1, p2 (0.1, lower index)
//   q4: silent                             -> no prediction, miss, confidence -inf
Eigen::MatrixXd example_scores() {
  Eigen::MatrixXd scores(5, 6);
  scores << 0.9, 0.1, 0.2, 0.0, 0.3, 0.0,  //
      0.5, 0.4, 0.5, 0.1, 0.0, 0.0,        //
      0.2, 0.3, 0.6, 0.6, 0.1, 0.0,        //
      0.7, 0.1, 0.1, 0.1, 0.2, 0.8,        //
      0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  return scores;
}
const std::vector<bool> kExampleSilent{false, false, false, false, true};

TEST(Evaluate, PredictionsTiesAndSilentQuery) {
  const Evaluation e = evaluate(example_scores(), GroundTruth::index_aligned(5, 6, 0), kExampleSilent);
  EXPECT_EQ(e.queries, 5u);
  EXPECT_EQ(e.places, 6u);
  EXPECT_EQ(e.predictions, (std::vector<std::ptrdiff_t>{0, 0, 2, 5, kNoPrediction}));
  EXPECT_EQ(e.correct, (std::vector<bool>{true, false, true, false, false}));
  EXPECT_EQ(e.ties, 2u);  // q1 and q2; the silent q4 (all zero) is not counted
  EXPECT_EQ(e.silent, 1u);
  EXPECT_NEAR(e.p_at_100r, 2.0 / 5.0, kEpsilon);
}

TEST(Evaluate, RecallAtN) {
  // Ranks of the correct place: q0 0, q1 2, q2 0, q3 5, q4 never.
  // R@1 = R@2 = 2/5, R@3 = R@4 = R@5 = 3/5, R@6 .. R@25 = 4/5 (the silent query never counts).
  const Evaluation e = evaluate(example_scores(), GroundTruth::index_aligned(5, 6, 0), kExampleSilent);
  ASSERT_EQ(e.recall_curve.size(), static_cast<std::size_t>(kMaxRecallN));
  EXPECT_NEAR(e.recall_at(1), 0.4, kEpsilon);
  EXPECT_NEAR(e.recall_at(2), 0.4, kEpsilon);
  EXPECT_NEAR(e.recall_at(3), 0.6, kEpsilon);
  EXPECT_NEAR(e.recall_at(5), 0.6, kEpsilon);
  EXPECT_NEAR(e.recall_at(6), 0.8, kEpsilon);
  EXPECT_NEAR(e.recall_at(10), 0.8, kEpsilon);
  EXPECT_NEAR(e.recall_at(15), 0.8, kEpsilon);
  EXPECT_NEAR(e.recall_at(20), 0.8, kEpsilon);
  EXPECT_NEAR(e.recall_at(25), 0.8, kEpsilon);
  EXPECT_EQ(e.recall_at(1), e.p_at_100r);
  EXPECT_THROW(e.recall_at(0), ParameterError);
  EXPECT_THROW(e.recall_at(26), ParameterError);
}

TEST(Evaluate, PrecisionRecallCurveAucAndRecallAtFullPrecision) {
  // Confidences high to low: q0 0.9 (correct), q3 0.8 (wrong), q2 0.6 (correct), q1 0.5 (wrong),
  // q4 -inf (silent, wrong). Recall divides by the 5 queries.
  //   t = 0.9 : 1 accepted, 1 correct -> P 1,   R 0.2
  //   t = 0.8 : 2 accepted, 1 correct -> P 1/2, R 0.2
  //   t = 0.6 : 3 accepted, 2 correct -> P 2/3, R 0.4
  //   t = 0.5 : 4 accepted, 2 correct -> P 1/2, R 0.4
  //   t = -inf: 5 accepted, 2 correct -> P 2/5, R 0.4   (= P@100R)
  // AUC = 0.2 * 1 + 0 * 1/2 + 0.2 * 2/3 + 0 + 0 = 1/3. Recall at 100 % precision = 0.2.
  const Evaluation e = evaluate(example_scores(), GroundTruth::index_aligned(5, 6, 0), kExampleSilent);
  ASSERT_EQ(e.pr_curve.size(), 5u);
  const std::vector<double> thresholds{0.9, 0.8, 0.6, 0.5, kMinusInfinity};
  const std::vector<std::size_t> accepted{1, 2, 3, 4, 5};
  const std::vector<std::size_t> correct{1, 1, 2, 2, 2};
  const std::vector<double> precision{1.0, 0.5, 2.0 / 3.0, 0.5, 0.4};
  const std::vector<double> recall{0.2, 0.2, 0.4, 0.4, 0.4};
  for (std::size_t i = 0; i < 5; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(e.pr_curve[i].threshold, thresholds[i]);
    EXPECT_EQ(e.pr_curve[i].accepted, accepted[i]);
    EXPECT_EQ(e.pr_curve[i].correct, correct[i]);
    EXPECT_NEAR(e.pr_curve[i].precision, precision[i], kEpsilon);
    EXPECT_NEAR(e.pr_curve[i].recall, recall[i], kEpsilon);
  }
  EXPECT_NEAR(e.pr_auc, 1.0 / 3.0, kEpsilon);
  EXPECT_NEAR(e.recall_at_100p, 0.2, kEpsilon);
}

TEST(Evaluate, ToleranceWidensTheCorrectPlaces) {
  // Tolerance 1: q1's prediction p0 is within 1 of place 1 -> correct. q3's correct places are
  // p2 (0.1), p3 (0.1), p4 (0.2); the best of them, p4, ranks 2 (after p5, p0).
  // Correct: q0, q1, q2 -> P@100R = 3/5; R@3 = 4/5 (q3); R@25 = 4/5 (q4 silent).
  const Evaluation e = evaluate(example_scores(), GroundTruth::index_aligned(5, 6, 1), kExampleSilent);
  EXPECT_EQ(e.correct, (std::vector<bool>{true, true, true, false, false}));
  EXPECT_NEAR(e.p_at_100r, 0.6, kEpsilon);
  EXPECT_NEAR(e.recall_at(2), 0.6, kEpsilon);
  EXPECT_NEAR(e.recall_at(3), 0.8, kEpsilon);
  EXPECT_NEAR(e.recall_at(25), 0.8, kEpsilon);
}

TEST(Evaluate, QueriesSharingAConfidenceAreAcceptedTogether) {
  // q0: best p0 (0.5) correct; q1: best p0 (0.5) wrong, p1 ranked 2; q2: best p2 (0.3) correct.
  //   t = 0.5: 2 accepted, 1 correct -> P 1/2, R 1/3
  //   t = 0.3: 3 accepted, 2 correct -> P 2/3, R 2/3
  // AUC = 1/3 * 1/2 + 1/3 * 2/3 = 7/18. No point has precision 1 -> recall at 100 % precision 0.
  Eigen::MatrixXd scores(3, 3);
  scores << 0.5, 0.2, 0.1,  //
      0.5, 0.1, 0.2,        //
      0.1, 0.2, 0.3;
  const Evaluation e = evaluate(scores, GroundTruth::index_aligned(3, 3, 0));
  EXPECT_EQ(e.ties, 0u);
  EXPECT_EQ(e.silent, 0u);
  ASSERT_EQ(e.pr_curve.size(), 2u);
  EXPECT_EQ(e.pr_curve[0].accepted, 2u);
  EXPECT_NEAR(e.pr_curve[0].precision, 0.5, kEpsilon);
  EXPECT_NEAR(e.pr_curve[0].recall, 1.0 / 3.0, kEpsilon);
  EXPECT_NEAR(e.pr_curve[1].precision, 2.0 / 3.0, kEpsilon);
  EXPECT_NEAR(e.pr_curve[1].recall, 2.0 / 3.0, kEpsilon);
  EXPECT_NEAR(e.pr_auc, 7.0 / 18.0, kEpsilon);
  EXPECT_EQ(e.recall_at_100p, 0.0);
  EXPECT_NEAR(e.recall_at(1), 2.0 / 3.0, kEpsilon);
  EXPECT_NEAR(e.recall_at(2), 2.0 / 3.0, kEpsilon);
  EXPECT_NEAR(e.recall_at(3), 1.0, kEpsilon);
  EXPECT_NEAR(e.recall_at(5), 1.0, kEpsilon);
}

TEST(Evaluate, PerfectMatchingHasUnitAreaAndFullRecallAtFullPrecision) {
  // Diagonal 1, elsewhere 0, confidences all 1: one point, P 1, R 1; AUC = 1.
  const Evaluation e = evaluate(Eigen::MatrixXd::Identity(4, 4), GroundTruth::index_aligned(4, 4, 0));
  EXPECT_EQ(e.p_at_100r, 1.0);
  ASSERT_EQ(e.pr_curve.size(), 1u);
  EXPECT_EQ(e.pr_auc, 1.0);
  EXPECT_EQ(e.recall_at_100p, 1.0);
}

TEST(Evaluate, QueryWithoutCorrectPlaceIsAlwaysAMiss) {
  // Query 1 has no correct place; its prediction still exists, but it never counts.
  const GroundTruth truth(2, {{0}, {}});
  const Evaluation e = evaluate(Eigen::MatrixXd::Identity(2, 2), truth);
  EXPECT_EQ(e.predictions, (std::vector<std::ptrdiff_t>{0, 1}));
  EXPECT_EQ(e.correct, (std::vector<bool>{true, false}));
  EXPECT_EQ(e.recall_at(25), 0.5);
}

TEST(Evaluate, RejectsInconsistentInput) {
  const Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(3, 4);
  EXPECT_THROW(evaluate(scores, GroundTruth::index_aligned(3, 5, 0)), ParameterError);
  EXPECT_THROW(evaluate(scores, GroundTruth::index_aligned(2, 4, 0)), ParameterError);
  EXPECT_THROW(evaluate(scores, GroundTruth::index_aligned(3, 4, 0), {true, false}), ParameterError);
  EXPECT_THROW(evaluate(Eigen::MatrixXd(0, 0), GroundTruth::index_aligned(0, 0, 0)), ParameterError);
  Eigen::MatrixXd with_nan = scores;
  with_nan(1, 2) = std::nan("");
  try {
    evaluate(with_nan, GroundTruth::index_aligned(3, 4, 0));
    FAIL() << "a NaN score was accepted";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string(error.what()).find("query 1, place 2"), std::string::npos) << error.what();
  }
}

// S (5 x 5) has a strong diagonal except query 2, whose raw best place is 3 (4 > 3):
//   S = [5 1 0 2 1]      D = 5 - S = [0 4 5 3 4]
//       [0 5 1 0 2]                  [5 0 4 5 3]
//       [1 0 3 4 0]                  [4 5 2 1 5]
//       [2 1 0 5 1]                  [3 4 5 0 4]
//       [0 3 1 1 5]                  [5 2 4 4 0]
Eigen::MatrixXd sequence_example() {
  Eigen::MatrixXd scores(5, 5);
  scores << 5, 1, 0, 2, 1,  //
      0, 5, 1, 0, 2,        //
      1, 0, 3, 4, 0,        //
      2, 1, 0, 5, 1,        //
      0, 3, 1, 1, 5;
  return scores;
}

void expect_matrix_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  ASSERT_EQ(actual.rows(), expected.rows());
  ASSERT_EQ(actual.cols(), expected.cols());
  for (Eigen::Index q = 0; q < expected.rows(); ++q) {
    for (Eigen::Index p = 0; p < expected.cols(); ++p) EXPECT_NEAR(actual(q, p), expected(q, p), kEpsilon) << q << "," << p;
  }
}

TEST(SequenceScores, LengthTwo) {
  // D_2[q, p] = (D[q, p] + D[q+1, p+1]) / 2; the last row and column keep the single D[q, p].
  //   row 0: (0+0)/2 (4+4)/2 (5+5)/2 (3+3)/2  4
  //   row 1: (5+5)/2 (0+2)/2 (4+1)/2 (5+5)/2  3
  //   row 2: (4+4)/2 (5+5)/2 (2+0)/2 (1+4)/2  5
  //   row 3: (3+2)/2 (4+4)/2 (5+4)/2 (0+0)/2  4
  //   row 4:  5       2       4       4       0
  Eigen::MatrixXd distance(5, 5);
  distance << 0, 4, 5, 3, 4,  //
      5, 1, 2.5, 5, 3,        //
      4, 5, 1, 2.5, 5,        //
      2.5, 4, 4.5, 0, 4,      //
      5, 2, 4, 4, 0;
  const Eigen::MatrixXd scores = sequence_scores(sequence_example(), 2);
  expect_matrix_near(scores, -distance);
  // The sequence repairs query 2: raw P@100R 4/5, with L = 2 every query is correct.
  const GroundTruth truth = GroundTruth::index_aligned(5, 5, 0);
  EXPECT_NEAR(evaluate(sequence_example(), truth).p_at_100r, 0.8, kEpsilon);
  const Evaluation e = evaluate(scores, truth);
  EXPECT_EQ(e.predictions, (std::vector<std::ptrdiff_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(e.p_at_100r, 1.0);
}

TEST(SequenceScores, LengthThreeAveragesTheShortenedWindowsAtTheEnds) {
  // n = min(3, 5 - q, 5 - p) pairs are averaged.
  //   row 0: (0+0+2)/3 (4+4+1)/3 (5+5+5)/3 (3+3)/2 4
  //   row 1: (5+5+5)/3 (0+2+0)/3 (4+1+4)/3 (5+5)/2 3
  //   row 2: (4+4+4)/3 (5+5+4)/3 (2+0+0)/3 (1+4)/2 5
  //   row 3: (3+2)/2   (4+4)/2   (5+4)/2   (0+0)/2 4
  //   row 4:  5         2         4         4      0
  Eigen::MatrixXd distance(5, 5);
  distance << 2.0 / 3, 3, 5, 3, 4,  //
      5, 2.0 / 3, 3, 5, 3,          //
      4, 14.0 / 3, 2.0 / 3, 2.5, 5, //
      2.5, 4, 4.5, 0, 4,            //
      5, 2, 4, 4, 0;
  expect_matrix_near(sequence_scores(sequence_example(), 3), -distance);
}

TEST(SequenceScores, LengthOneShiftsByTheMaximumAndNonSquareWorks) {
  Eigen::MatrixXd scores(2, 3);
  scores << 1, 2, 3,  //
      4, 5, 6;
  Eigen::MatrixXd expected(2, 3);
  expected << -5, -4, -3,  //
      -2, -1, 0;
  expect_matrix_near(sequence_scores(scores, 1), expected);
  // L = 2 on 2 x 3: D = [5 4 3; 2 1 0]; row 0: (5+1)/2 (4+0)/2 3; row 1: 2 1 0.
  expected << -3, -2, -3,  //
      -2, -1, 0;
  expect_matrix_near(sequence_scores(scores, 2), expected);
  EXPECT_THROW(sequence_scores(scores, 0), ParameterError);
}

TEST(SequenceSilent, QueryIsSilentWhenItsWholeWindowIs) {
  // L = 2 windows: {0,1} {1,2} {2,3} {3,4} {4}.
  const std::vector<bool> silent{false, true, true, false, true};
  EXPECT_EQ(sequence_silent(silent, 2), (std::vector<bool>{false, true, false, false, true}));
  EXPECT_EQ(sequence_silent(silent, 1), silent);
  EXPECT_THROW(sequence_silent(silent, 0), ParameterError);
}

}  // namespace
}  // namespace neuroshard::ensemble
