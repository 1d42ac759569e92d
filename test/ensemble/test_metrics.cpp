// Metrics on small score matrices whose answers are worked out by hand in the comments.
#include "neuroshard/ensemble/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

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
// top = 5, bottom = 0: a pair whose place does not exist counts top - bottom = 5.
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

std::vector<std::ptrdiff_t> predictions_of(const Eigen::MatrixXd& scores) {
  return evaluate(scores, GroundTruth::index_aligned(static_cast<std::size_t>(scores.rows()),
                                                     static_cast<std::size_t>(scores.cols()), 0))
      .predictions;
}

std::size_t correct_of(const std::vector<std::ptrdiff_t>& predictions) {
  std::size_t correct = 0;
  for (std::size_t q = 0; q < predictions.size(); ++q)
    correct += predictions[q] == static_cast<std::ptrdiff_t>(q) ? 1 : 0;
  return correct;
}

// The rule sequence_scores followed before the backward windows, for comparison only: a FORWARD
// window D[q + k, p + k], k < n = min(L, queries - q, places - p), shortened at the end of the
// matrix and averaged over the pairs that exist, D = max(S) - S.
const auto forward_window_scores = [](const Eigen::MatrixXd& scores, int length) {
  const double top = scores.maxCoeff();
  Eigen::MatrixXd result(scores.rows(), scores.cols());
  for (Eigen::Index q = 0; q < scores.rows(); ++q)
    for (Eigen::Index p = 0; p < scores.cols(); ++p) {
      const Eigen::Index n = std::min<Eigen::Index>({length, scores.rows() - q, scores.cols() - p});
      double difference = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) difference += top - scores(q + k, p + k);
      result(q, p) = -difference / static_cast<double>(n);
    }
  return result;
};

// A deterministic uniform number in [0, 1) for (seed, q, p) (splitmix64), the same on every platform.
double unit(std::uint64_t seed, Eigen::Index q, Eigen::Index p) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(q) * 0xBF58476D1CE4E5B9ull +
                    static_cast<std::uint64_t>(p) * 0x94D049BB133111EBull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// First-spike-like scores in [0, 1]: most off-diagonal cells 0 (no spike), the others weak; the
// diagonal strong but sometimes 0 or weak, so that single queries are often wrong.
Eigen::MatrixXd first_spike_like(Eigen::Index n, std::uint64_t seed) {
  Eigen::MatrixXd scores(n, n);
  for (Eigen::Index q = 0; q < n; ++q)
    for (Eigen::Index p = 0; p < n; ++p) {
      const double u = unit(seed, q, p), v = unit(seed + 1, q, p);
      scores(q, p) = q == p ? (u < 0.15 ? 0.0 : 0.4 + 0.6 * v) : (u < 0.7 ? 0.0 : 0.6 * v);
    }
  return scores;
}

// Count-like scores (spike counts): off-diagonal 0 .. 3, diagonal 2 .. 6.
Eigen::MatrixXd count_like(Eigen::Index n, std::uint64_t seed) {
  Eigen::MatrixXd scores(n, n);
  for (Eigen::Index q = 0; q < n; ++q)
    for (Eigen::Index p = 0; p < n; ++p)
      scores(q, p) = q == p ? 2.0 + std::floor(5.0 * unit(seed, q, p)) : std::floor(4.0 * unit(seed, q, p));
  return scores;
}

TEST(SequenceScores, LengthTwo) {
  // n_q = min(2, q + 1): query 0 keeps its single D[0, p]; the others average D[q, p] and
  // D[q-1, p-1], place 0 counting top - bottom = 5 for the missing D[q-1, -1].
  //   row 0:  0       4       5       3       4
  //   row 1: (5+5)/2 (0+0)/2 (4+4)/2 (5+5)/2 (3+3)/2
  //   row 2: (4+5)/2 (5+5)/2 (2+0)/2 (1+4)/2 (5+5)/2
  //   row 3: (3+5)/2 (4+4)/2 (5+5)/2 (0+2)/2 (4+1)/2
  //   row 4: (5+5)/2 (2+3)/2 (4+4)/2 (4+5)/2 (0+0)/2
  Eigen::MatrixXd distance(5, 5);
  distance << 0, 4, 5, 3, 4,  //
      5, 0, 4, 5, 3,          //
      4.5, 5, 1, 2.5, 5,      //
      4, 4, 5, 1, 2.5,        //
      5, 2.5, 4, 4.5, 0;
  const Eigen::MatrixXd scores = sequence_scores(sequence_example(), 2);
  expect_matrix_near(scores, -distance);
  // The sequence repairs query 2: raw P@100R 4/5, with L = 2 every query is correct.
  const GroundTruth truth = GroundTruth::index_aligned(5, 5, 0);
  EXPECT_NEAR(evaluate(sequence_example(), truth).p_at_100r, 0.8, kEpsilon);
  const Evaluation e = evaluate(scores, truth);
  EXPECT_EQ(e.predictions, (std::vector<std::ptrdiff_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(e.p_at_100r, 1.0);
}

TEST(SequenceScores, LengthThreeCountsTheMissingPairsAsTheWorstDifference) {
  // Pairs (q - k, p - k), k < n_q = min(3, q + 1); a pair before place 0 counts 5.
  //   row 0:  0         4         5         3         4
  //   row 1: (5+5)/2   (0+0)/2   (4+4)/2   (5+5)/2   (3+3)/2
  //   row 2: (4+5+5)/3 (5+5+5)/3 (2+0+0)/3 (1+4+4)/3 (5+5+5)/3
  //   row 3: (3+5+5)/3 (4+4+5)/3 (5+5+5)/3 (0+2+0)/3 (4+1+4)/3
  //   row 4: (5+5+5)/3 (2+3+5)/3 (4+4+4)/3 (4+5+5)/3 (0+0+2)/3
  Eigen::MatrixXd distance(5, 5);
  distance << 0, 4, 5, 3, 4,                     //
      5, 0, 4, 5, 3,                             //
      14.0 / 3, 5, 2.0 / 3, 3, 5,                //
      13.0 / 3, 13.0 / 3, 5, 2.0 / 3, 3,         //
      5, 10.0 / 3, 4, 14.0 / 3, 2.0 / 3;
  expect_matrix_near(sequence_scores(sequence_example(), 3), -distance);
  EXPECT_EQ(predictions_of(sequence_scores(sequence_example(), 3)), (std::vector<std::ptrdiff_t>{0, 1, 2, 3, 4}));
}

TEST(SequenceScores, LengthOneShiftsByTheMaximumAndNonSquareWorks) {
  Eigen::MatrixXd scores(2, 3);
  scores << 1, 2, 3,  //
      4, 5, 6;
  Eigen::MatrixXd expected(2, 3);
  expected << -5, -4, -3,  //
      -2, -1, 0;
  expect_matrix_near(sequence_scores(scores, 1), expected);
  // L = 2 on 2 x 3: D = [5 4 3; 2 1 0], top - bottom = 6 - 1 = 5;
  // row 0 (n = 1): 5 4 3; row 1 (n = 2): (2+5)/2 (1+5)/2 (0+4)/2.
  expected << -5, -4, -3,  //
      -3.5, -3, -2;
  expect_matrix_near(sequence_scores(scores, 2), expected);
  // Longer than the matrix: the windows are as long as the queries that exist.
  expect_matrix_near(sequence_scores(scores, 7), expected);
  // 3 x 2, L = 3: S = [1 2; 3 4; 5 6], D = [5 4; 3 2; 1 0], top - bottom = 5;
  // row 0: 5 4; row 1: (3+5)/2 (2+5)/2; row 2: (1+5+5)/3 (0+3+5)/3.
  Eigen::MatrixXd tall(3, 2);
  tall << 1, 2,  //
      3, 4,      //
      5, 6;
  Eigen::MatrixXd tall_expected(3, 2);
  tall_expected << -5, -4,  //
      -4, -3.5,             //
      -11.0 / 3, -8.0 / 3;
  expect_matrix_near(sequence_scores(tall, 3), tall_expected);
  EXPECT_THROW(sequence_scores(scores, 0), ParameterError);
  EXPECT_THROW(sequence_scores(Eigen::MatrixXd(0, 3), 2), ParameterError);
}

TEST(SequenceScores, FirstSpikeLikeFourByFourByHand) {
  // Values in [0, 1] with zeros (no spike): top = 1, bottom = 0, a missing pair counts 1.
  //   S = [0.9 0   0.2 0  ]      D = 1 - S = [0.1 1   0.8 1  ]
  //       [0   0.8 0   0.5]                  [1   0.2 1   0.5]
  //       [0.3 0   0.7 0  ]                  [0.7 1   0.3 1  ]
  //       [0   0.1 0   1  ]                  [1   0.9 1   0  ]
  // L = 3, n_q = 1, 2, 3, 3:
  //   row 0:  0.1             1               0.8             1
  //   row 1: (1+1)/2         (0.2+0.1)/2     (1+1)/2         (0.5+0.8)/2
  //   row 2: (0.7+1+1)/3     (1+1+1)/3       (0.3+0.2+0.1)/3 (1+1+1)/3
  //   row 3: (1+1+1)/3       (0.9+0.7+1)/3   (1+1+1)/3       (0+0.3+0.2)/3
  Eigen::MatrixXd scores(4, 4);
  scores << 0.9, 0, 0.2, 0,  //
      0, 0.8, 0, 0.5,        //
      0.3, 0, 0.7, 0,        //
      0, 0.1, 0, 1;
  Eigen::MatrixXd distance(4, 4);
  distance << 0.1, 1, 0.8, 1,    //
      1, 0.15, 1, 0.65,          //
      0.9, 1, 0.2, 1,            //
      1, 2.6 / 3, 1, 0.5 / 3;
  expect_matrix_near(sequence_scores(scores, 3), -distance);
  EXPECT_EQ(predictions_of(sequence_scores(scores, 3)), (std::vector<std::ptrdiff_t>{0, 1, 2, 3}));
}

TEST(SequenceScores, CountLikeFourByFourByHand) {
  // Spike counts whose minimum is not 0: top = 7, bottom = 1, a missing pair counts 6 (not 7).
  //   S = [6 1 2 1]      D = 7 - S = [1 6 5 6]
  //       [2 5 1 3]                  [5 2 6 4]
  //       [1 2 4 1]                  [6 5 3 6]
  //       [3 1 2 7]                  [4 6 5 0]
  // L = 3, n_q = 1, 2, 3, 3:
  //   row 0:  1         6         5         6
  //   row 1: (5+6)/2   (2+1)/2   (6+6)/2   (4+5)/2
  //   row 2: (6+6+6)/3 (5+5+6)/3 (3+2+1)/3 (6+6+6)/3
  //   row 3: (4+6+6)/3 (6+6+6)/3 (5+5+5)/3 (0+3+2)/3
  Eigen::MatrixXd scores(4, 4);
  scores << 6, 1, 2, 1,  //
      2, 5, 1, 3,        //
      1, 2, 4, 1,        //
      3, 1, 2, 7;
  Eigen::MatrixXd distance(4, 4);
  distance << 1, 6, 5, 6,          //
      5.5, 1.5, 6, 4.5,            //
      6, 16.0 / 3, 2, 6,           //
      16.0 / 3, 6, 5, 5.0 / 3;
  expect_matrix_near(sequence_scores(scores, 3), -distance);
  EXPECT_EQ(predictions_of(sequence_scores(scores, 3)), (std::vector<std::ptrdiff_t>{0, 1, 2, 3}));
}

TEST(SequenceScores, BothScoreKindsAreAnsweredByTheirOwnPlaces) {
  constexpr Eigen::Index kPlaces = 60;
  for (const bool counts : {false, true}) {
    const Eigen::MatrixXd scores = counts ? count_like(kPlaces, 11) : first_spike_like(kPlaces, 12);
    SCOPED_TRACE(counts ? "count-like" : "first-spike-like");
    if (!counts) {  // the fixture is what it says: in [0, 1], mostly zeros
      EXPECT_GE(scores.minCoeff(), 0.0);
      EXPECT_LE(scores.maxCoeff(), 1.0);
      EXPECT_GT((scores.array() == 0.0).count(), kPlaces * kPlaces / 2);
    }
    const std::size_t raw = correct_of(predictions_of(scores));
    for (const int length : {3, 10}) {
      SCOPED_TRACE("L = " + std::to_string(length));
      const std::vector<std::ptrdiff_t> predictions = predictions_of(sequence_scores(scores, length));
      const std::size_t correct = correct_of(predictions);
      EXPECT_GT(correct, raw);  // the sequence repairs queries
      // L = 3: at least 90 % (first-spike-like 54 of 60, count-like 57); L = 10: every query.
      EXPECT_GE(correct, length == 3 ? 54u : 60u);
      // No pull towards the end of the block: the last L places answer about their own queries.
      std::size_t at_the_end = 0;
      for (std::ptrdiff_t p : predictions) at_the_end += p >= kPlaces - length ? 1 : 0;
      EXPECT_LE(at_the_end, static_cast<std::size_t>(length) + 1);
    }
  }
}

TEST(SequenceScores, AStrongCellOrColumnAtTheLastPlaceDoesNotCaptureTheAnswers) {
  // Index-aligned scores: 0.5 everywhere, 0.6 on the diagonal.
  constexpr Eigen::Index kPlaces = 40;
  Eigen::MatrixXd aligned = Eigen::MatrixXd::Constant(kPlaces, kPlaces, 0.5);
  aligned.diagonal().setConstant(0.6);
  for (const int length : {3, 10}) {
    SCOPED_TRACE("L = " + std::to_string(length));
    // One huge cell at (query 20, the last place): only query 20's window ends there, so only
    // query 20 is answered with it (the forward windows gave it to queries 21 - L .. 20).
    Eigen::MatrixXd cell = aligned;
    cell(20, kPlaces - 1) = 50.0;
    const std::vector<std::ptrdiff_t> predictions = predictions_of(sequence_scores(cell, length));
    for (std::size_t q = 0; q < static_cast<std::size_t>(kPlaces); ++q)
      EXPECT_EQ(predictions[q], q == 20 ? kPlaces - 1 : static_cast<std::ptrdiff_t>(q)) << "query " << q;
    const std::vector<std::ptrdiff_t> forward = predictions_of(forward_window_scores(cell, length));
    EXPECT_EQ(correct_of(forward), static_cast<std::size_t>(kPlaces - length));
    // The whole last column stronger than the diagonal (0.65): a single query's best place, but a
    // full window holds one cell of it. Only query 0, whose window is itself, answers with it.
    Eigen::MatrixXd column = aligned;
    column.col(kPlaces - 1).setConstant(0.65);
    const std::vector<std::ptrdiff_t> answers = predictions_of(sequence_scores(column, length));
    for (std::size_t q = 0; q < static_cast<std::size_t>(kPlaces); ++q)
      EXPECT_EQ(answers[q], q == 0 ? kPlaces - 1 : static_cast<std::ptrdiff_t>(q)) << "query " << q;
    // The forward windows answered every query with the last place (its window of one pair).
    EXPECT_EQ(predictions_of(forward_window_scores(column, length)), std::vector<std::ptrdiff_t>(kPlaces, kPlaces - 1));
  }
}

TEST(SequenceScores, BackwardWindowsRepairWhatTheForwardWindowsGaveToTheLastPlace) {
  // A weak, uneven diagonal and a last place that is the single best of queries 1 .. 4:
  //   S = [0.6 0   0   0   0   0.5]
  //       [0   0.4 0   0   0   0.7]
  //       [0   0   0.8 0   0   0.7]
  //       [0   0   0   0.4 0   0.7]
  //       [0   0   0   0   0.6 0.7]
  //       [0   0   0   0   0   0.9]
  // Forward windows, L = 3 (means of S; the same order as of -D): query 1's diagonal
  // (0.4+0.8+0.4)/3 = 0.53, query 2's (0.8+0.4+0.6)/3 = 0.6, query 3's (0.4+0.6+0.9)/3 = 0.63,
  // all below the last place's window of the single 0.7: answers 0 5 5 5 4 5.
  // Backward windows, L = 3, a missing pair counted as bottom = 0: the last place's windows are
  // (0.7 + 0 ...)/n_q, query 1's diagonal (0.4+0.6)/2 = 0.5 > (0.7+0)/2, query 2's 0.6 > 0.7/3,
  // and so on: answers 0 1 2 3 4 5.
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(6, 6);
  scores.diagonal() << 0.6, 0.4, 0.8, 0.4, 0.6, 0.9;
  scores.col(5).head(5) << 0.5, 0.7, 0.7, 0.7, 0.7;
  EXPECT_EQ(predictions_of(forward_window_scores(scores, 3)), (std::vector<std::ptrdiff_t>{0, 5, 5, 5, 4, 5}));
  EXPECT_EQ(predictions_of(sequence_scores(scores, 3)), (std::vector<std::ptrdiff_t>{0, 1, 2, 3, 4, 5}));
  // Raw scores: queries 1, 3 and 4 take the last place.
  EXPECT_EQ(predictions_of(scores), (std::vector<std::ptrdiff_t>{0, 5, 2, 5, 5, 5}));
}

TEST(SequenceSilent, QueryIsSilentWhenItsWholeWindowIs) {
  // L = 2 windows: {0} {0,1} {1,2} {2,3} {3,4}.
  const std::vector<bool> silent{false, true, true, false, true};
  EXPECT_EQ(sequence_silent(silent, 2), (std::vector<bool>{false, false, true, false, false}));
  EXPECT_EQ(sequence_silent(silent, 1), silent);
  // L = 3 windows: {0} {0,1} {0,1,2} {1,2,3} {2,3,4}.
  const std::vector<bool> silent_start{true, true, false, true, true};
  EXPECT_EQ(sequence_silent(silent_start, 3), (std::vector<bool>{true, true, false, false, false}));
  EXPECT_EQ(sequence_silent(silent_start, 2), (std::vector<bool>{true, true, false, false, true}));
  EXPECT_TRUE(sequence_silent({}, 3).empty());
  EXPECT_THROW(sequence_silent(silent, 0), ParameterError);
}

}  // namespace
}  // namespace neuroshard::ensemble
