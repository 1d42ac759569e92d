#pragma once
// Place-recognition accuracy of a score matrix (queries x places, higher = better match).
//
// Conventions, shared by every method so that numbers can be compared:
// - Prediction of a query: the place with the highest score; among equal best scores the lowest
//   place index. `ties` counts the (non-silent) queries whose best score was shared.
// - A silent query (its network produced no spike) has no prediction, is a miss for every
//   metric, and has the lowest confidence (-infinity).
// - P@100R: fraction of all queries whose forced best match is correct (= R@1).
// - R@N: fraction of queries with a correct place among the N best-ranked places; ranking is by
//   score, equal scores ranked by lowest place index.
// - Precision-recall curve: the confidence of a query is its best score. The threshold sweeps
//   the distinct confidences from high to low; at threshold t every query with confidence >= t
//   is accepted: precision = correct accepted / accepted, recall = correct accepted / queries.
//   (The final point accepts every query, so its precision equals P@100R.)
// - AUC: step-wise average precision, AUC = sum_i (R_i - R_{i-1}) * P_i over the curve points in
//   sweep order with R_0 = 0 (no interpolation between points).
// - Recall at 100 % precision: the largest recall of a point whose precision is exactly 1, or 0.
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

#include "neuroshard/ensemble/ground_truth.hpp"

namespace neuroshard::ensemble {

struct RankedPlaces;  // ranked_places.hpp

// The N of the reported R@N.
inline constexpr std::array<int, 6> kReportedRecallN{1, 5, 10, 15, 20, 25};
// Evaluation computes R@N for every N in 1..kMaxRecallN.
inline constexpr int kMaxRecallN = 25;
// Prediction of a silent query.
inline constexpr std::ptrdiff_t kNoPrediction = -1;

struct PrecisionRecallPoint {
  double threshold = 0.0;  // accepted: confidence >= threshold (-infinity for the silent queries)
  std::size_t accepted = 0;
  std::size_t correct = 0;  // correct among accepted
  double precision = 0.0;
  double recall = 0.0;
};

struct Evaluation {
  std::size_t queries = 0;
  std::size_t places = 0;
  std::size_t silent = 0;                   // queries without any spike
  std::vector<std::ptrdiff_t> predictions;  // per query: best place, kNoPrediction when silent
  std::vector<bool> correct;                // per query: prediction is a correct place
  std::size_t ties = 0;                     // non-silent queries whose best score was shared
  double p_at_100r = 0.0;
  std::vector<double> recall_curve;  // recall_curve[n - 1] = R@n for n = 1..kMaxRecallN
  std::vector<PrecisionRecallPoint> pr_curve;
  double pr_auc = 0.0;  // step-wise average precision
  double recall_at_100p = 0.0;

  // R@n for 1 <= n <= kMaxRecallN (throws ParameterError otherwise).
  double recall_at(int n) const;
};

// Name of the AUC rule, written next to the number in result files.
inline constexpr const char* kPrAucRule = "step-wise average precision: sum_i (R_i - R_{i-1}) * P_i, R_0 = 0";

// Throws ParameterError when the shapes of scores, truth and silent disagree (silent may be
// empty: no query is silent), when the matrix is empty, or when a score is not finite.
Evaluation evaluate(const Eigen::MatrixXd& scores, const GroundTruth& truth, const std::vector<bool>& silent = {});
// The same from the ranking of the score matrix (rank_places; merged from column blocks scored
// apart): evaluate(scores, ...) is evaluate(rank_places(scores, 0, places), ...).
Evaluation evaluate(const RankedPlaces& ranked, const GroundTruth& truth, const std::vector<bool>& silent = {});

// Sequence matching over the L queries seen so far. A query's sequence score compares the L
// queries that end at it (q - L + 1 .. q, the ones a robot has already seen) with the reference
// diagonal of the same length that ends at the place: the pairs (q - k, p - k), k = 0 .. n_q - 1,
// where n_q = min(L, q + 1) is the number of those queries that exist (the same for every place
// of the query, so the places of a query compete on windows of one length). With top and bottom
// the maximum and the minimum of the whole matrix and D = top - S, the difference of a pair is
// D[q - k, p - k] when the place p - k exists, and the worst possible difference top - bottom
// when it does not (p < n_q - 1: only p + 1 of the n_q pairs exist); so a window that does not
// fit is never scored above a full window with the same existing cells. The sequence score is
//   -D_L[q, p] = -(sum over the n_q pairs of their differences) / n_q,
// higher = better, so evaluate() applies unchanged. For a full window -D_L =
// (sum_{k<L} S[q - k, p - k]) / L - top. L = 1 gives S - top.
// Throws ParameterError when L < 1 or the matrix is empty.
Eigen::MatrixXd sequence_scores(const Eigen::MatrixXd& scores, int length);

// The same for one column block of a matrix scored in blocks (all of its queries), whose own
// places are first_place .. first_place + own - 1 of `places`. A window reaches back L - 1 places
// before the block, so `columns` holds the b = min(L - 1, first_place) places before the block,
// first_place - b .. first_place - 1, followed by the own places: b + own columns, the own ones
// last. `top` and `bottom` are the maximum and the minimum of the whole matrix. Returns the own
// columns of sequence_scores of the whole matrix (queries x own), bit for bit.
// Throws ParameterError when L < 1, the block lies outside the places, `columns` does not have
// b + own columns, or top and bottom are not finite with bottom <= top.
Eigen::MatrixXd sequence_scores_of_block(const Eigen::MatrixXd& columns, std::size_t own, std::size_t first_place,
                                         std::size_t places, double top, double bottom, int length);

// The silent flags that go with sequence_scores: query q is silent when every query of its
// window q - n_q + 1 .. q, n_q = min(L, q + 1), is silent.
std::vector<bool> sequence_silent(const std::vector<bool>& silent, int length);

}  // namespace neuroshard::ensemble
