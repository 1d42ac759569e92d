#include "neuroshard/ensemble/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/ranked_places.hpp"

namespace neuroshard::ensemble {
namespace {

void check_inputs(const Eigen::MatrixXd& scores, const GroundTruth& truth, const std::vector<bool>& silent) {
  if (scores.rows() == 0 || scores.cols() == 0) {
    fail_parameter("evaluate: score matrix is {} x {}, expected at least one query and one place", scores.rows(),
                   scores.cols());
  }
  const auto queries = static_cast<std::size_t>(scores.rows());
  const auto places = static_cast<std::size_t>(scores.cols());
  if (truth.queries() != queries || truth.places() != places) {
    fail_parameter("evaluate: score matrix is {} x {} but ground truth is {} x {} (queries x places)", queries, places,
                   truth.queries(), truth.places());
  }
  if (!silent.empty() && silent.size() != queries) {
    fail_parameter("evaluate: {} silent flags for {} queries", silent.size(), queries);
  }
  if (scores.allFinite()) return;
  for (Eigen::Index p = 0; p < scores.cols(); ++p) {
    for (Eigen::Index q = 0; q < scores.rows(); ++q) {
      if (!std::isfinite(scores(q, p))) fail_parameter("evaluate: score of query {}, place {} is {}", q, p, scores(q, p));
    }
  }
}

struct QueryOutcome {
  std::size_t best = 0;
  double confidence = 0.0;
  bool tie = false;
  bool correct = false;
  std::size_t rank_of_best_correct = std::numeric_limits<std::size_t>::max();  // 0 = first
};

// The prediction is the first-ranked place; the correct place ranked first among the correct
// ones decides R@N, its rank being its position in the ranking (beyond the kept depth: not
// counted by any reported R@N).
QueryOutcome rank_query(std::span<const double> scores, std::span<const std::size_t> places, const GroundTruth& truth,
                        std::size_t q) {
  QueryOutcome outcome;
  outcome.best = places.front();
  outcome.confidence = scores.front();
  outcome.tie = scores.size() > 1 && scores[1] == scores[0];
  if (truth.correct_places(q).empty()) return outcome;
  for (std::size_t r = 0; r < places.size(); ++r)
    if (truth.matches(q, places[r])) {
      outcome.rank_of_best_correct = r;
      break;
    }
  outcome.correct = outcome.rank_of_best_correct == 0;
  return outcome;
}

// Precision-recall points, AUC and recall at 100 % precision from per-query confidences.
void sweep_thresholds(const std::vector<double>& confidence, const std::vector<bool>& correct, Evaluation& result) {
  const std::size_t queries = confidence.size();
  std::vector<std::size_t> order(queries);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return confidence[a] > confidence[b]; });

  std::size_t accepted = 0;
  std::size_t correct_accepted = 0;
  double previous_recall = 0.0;
  for (std::size_t i = 0; i < queries;) {
    const double threshold = confidence[order[i]];
    for (; i < queries && confidence[order[i]] == threshold; ++i) {
      ++accepted;
      correct_accepted += correct[order[i]] ? 1 : 0;
    }
    PrecisionRecallPoint point;
    point.threshold = threshold;
    point.accepted = accepted;
    point.correct = correct_accepted;
    point.precision = static_cast<double>(correct_accepted) / static_cast<double>(accepted);
    point.recall = static_cast<double>(correct_accepted) / static_cast<double>(queries);
    result.pr_auc += (point.recall - previous_recall) * point.precision;
    previous_recall = point.recall;
    if (correct_accepted == accepted) result.recall_at_100p = std::max(result.recall_at_100p, point.recall);
    result.pr_curve.push_back(point);
  }
}

}  // namespace

double Evaluation::recall_at(int n) const {
  if (n < 1 || n > static_cast<int>(recall_curve.size())) {
    fail_parameter("recall_at: N = {}, expected 1 <= N <= {}", n, recall_curve.size());
  }
  return recall_curve[static_cast<std::size_t>(n - 1)];
}

Evaluation evaluate(const Eigen::MatrixXd& scores, const GroundTruth& truth, const std::vector<bool>& silent) {
  check_inputs(scores, truth, silent);
  return evaluate(rank_places(scores, 0, static_cast<std::size_t>(scores.cols())), truth, silent);
}

Evaluation evaluate(const RankedPlaces& ranked, const GroundTruth& truth, const std::vector<bool>& silent) {
  if (ranked.queries == 0 || ranked.places == 0)
    fail_parameter("evaluate: score matrix is {} x {}, expected at least one query and one place", ranked.queries,
                   ranked.places);
  if (truth.queries() != ranked.queries || truth.places() != ranked.places)
    fail_parameter("evaluate: score matrix is {} x {} but ground truth is {} x {} (queries x places)", ranked.queries,
                   ranked.places, truth.queries(), truth.places());
  if (!silent.empty() && silent.size() != ranked.queries)
    fail_parameter("evaluate: {} silent flags for {} queries", silent.size(), ranked.queries);
  for (std::size_t q = 0; q < ranked.queries; ++q)
    if (ranked.held[q] != std::min(kRankingDepth, ranked.places))
      fail_parameter("evaluate: query {} ranks {} places, expected {}", q, ranked.held[q],
                     std::min(kRankingDepth, ranked.places));
  Evaluation result;
  result.queries = ranked.queries;
  result.places = ranked.places;
  result.predictions.assign(result.queries, kNoPrediction);
  result.correct.assign(result.queries, false);

  std::vector<double> confidence(result.queries, -std::numeric_limits<double>::infinity());
  std::vector<std::size_t> hits_at_rank(kMaxRecallN, 0);  // hits_at_rank[r]: best correct place ranked r
  std::size_t correct_count = 0;
  for (std::size_t q = 0; q < result.queries; ++q) {
    if (!silent.empty() && silent[q]) {
      ++result.silent;
      continue;
    }
    const QueryOutcome outcome = rank_query(ranked.scores_of(q), ranked.places_of(q), truth, q);
    result.predictions[q] = static_cast<std::ptrdiff_t>(outcome.best);
    result.correct[q] = outcome.correct;
    confidence[q] = outcome.confidence;
    result.ties += outcome.tie ? 1 : 0;
    correct_count += outcome.correct ? 1 : 0;
    if (outcome.rank_of_best_correct < hits_at_rank.size()) ++hits_at_rank[outcome.rank_of_best_correct];
  }

  const auto queries = static_cast<double>(result.queries);
  result.p_at_100r = static_cast<double>(correct_count) / queries;
  std::size_t hits_within = 0;
  for (const std::size_t hits : hits_at_rank) {
    hits_within += hits;
    result.recall_curve.push_back(static_cast<double>(hits_within) / queries);
  }
  sweep_thresholds(confidence, result.correct, result);
  return result;
}

Eigen::MatrixXd sequence_scores(const Eigen::MatrixXd& scores, int length) {
  if (length < 1) fail_parameter("sequence_scores: sequence length L = {}, expected >= 1", length);
  if (scores.size() == 0)
    fail_parameter("sequence_scores: score matrix is {} x {}, expected at least one query and one place", scores.rows(),
                   scores.cols());
  const auto [bottom, top] = std::minmax_element(scores.data(), scores.data() + scores.size());
  const auto places = static_cast<std::size_t>(scores.cols());
  return sequence_scores_of_block(scores, places, 0, places, *top, *bottom, length);
}

Eigen::MatrixXd sequence_scores_of_block(const Eigen::MatrixXd& columns, std::size_t own, std::size_t first_place,
                                         std::size_t places, double top, double bottom, int length) {
  if (length < 1) fail_parameter("sequence_scores: sequence length L = {}, expected >= 1", length);
  if (first_place > places || own > places - first_place)
    fail_parameter("sequence_scores: places {}..{} lie outside the {} places", first_place, first_place + own, places);
  const auto reach = static_cast<std::size_t>(length - 1);
  const std::size_t before = std::min(reach, first_place);  // the places a window reaches before the block
  if (static_cast<std::size_t>(columns.cols()) != before + own)
    fail_parameter("sequence_scores: the block of {} places from place {} needs {} columns for L = {} (the {} places "
                   "before it, then its own), got {}",
                   own, first_place, before + own, length, before, columns.cols());
  if (!std::isfinite(top) || !std::isfinite(bottom) || top < bottom)
    fail_parameter("sequence_scores: maximum {} and minimum {} of the score matrix, expected finite ones with "
                   "minimum <= maximum",
                   top, bottom);
  const double worst = top - bottom;  // the difference of a pair whose place does not exist
  const Eigen::Index queries = columns.rows();
  Eigen::MatrixXd result(queries, static_cast<Eigen::Index>(own));
  for (Eigen::Index p = 0; p < static_cast<Eigen::Index>(own); ++p) {
    // Place first_place + p is column `at`; pair k is at place `place - k`, missing when that is < 0.
    const auto at = static_cast<Eigen::Index>(before) + p;
    const auto place = static_cast<Eigen::Index>(first_place) + p;
    for (Eigen::Index q = 0; q < queries; ++q) {
      const Eigen::Index pairs = std::min<Eigen::Index>(length, q + 1);
      double difference = 0.0;
      for (Eigen::Index k = 0; k < pairs; ++k) difference += k <= place ? top - columns(q - k, at - k) : worst;
      result(q, p) = -difference / static_cast<double>(pairs);
    }
  }
  return result;
}

std::vector<bool> sequence_silent(const std::vector<bool>& silent, int length) {
  if (length < 1) fail_parameter("sequence_silent: sequence length L = {}, expected >= 1", length);
  const std::size_t queries = silent.size();
  std::vector<bool> result(queries, false);
  for (std::size_t q = 0; q < queries; ++q) {
    const std::size_t first = q + 1 >= static_cast<std::size_t>(length) ? q + 1 - static_cast<std::size_t>(length) : 0;
    bool all_silent = true;
    for (std::size_t k = first; k <= q && all_silent; ++k) all_silent = silent[k];
    result[q] = all_silent;
  }
  return result;
}

}  // namespace neuroshard::ensemble
