#include "neuroshard/ensemble/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>

#include "neuroshard/core/error.hpp"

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

// Place p ranks before place c when its score is higher, or equal with a lower index.
bool ranks_before(double score_p, std::size_t p, double score_c, std::size_t c) {
  return score_p > score_c || (score_p == score_c && p < c);
}

struct QueryOutcome {
  std::size_t best = 0;
  double confidence = 0.0;
  bool tie = false;
  bool correct = false;
  std::size_t rank_of_best_correct = std::numeric_limits<std::size_t>::max();  // 0 = first
};

// `row` holds the scores of one query for every place.
QueryOutcome rank_query(std::span<const double> row, std::span<const std::size_t> correct_places) {
  QueryOutcome outcome;
  for (std::size_t p = 1; p < row.size(); ++p) {
    if (row[p] > row[outcome.best]) outcome.best = p;
  }
  outcome.confidence = row[outcome.best];
  for (std::size_t p = 0; p < row.size() && !outcome.tie; ++p) {
    outcome.tie = p != outcome.best && row[p] == outcome.confidence;
  }
  if (correct_places.empty()) return outcome;
  // The correct place ranked first among the correct ones decides R@N; its rank is the number
  // of places ranked before it.
  std::size_t best_correct = correct_places.front();
  for (const std::size_t c : correct_places) {
    if (ranks_before(row[c], c, row[best_correct], best_correct)) best_correct = c;
  }
  std::size_t rank = 0;
  for (std::size_t p = 0; p < row.size(); ++p) rank += ranks_before(row[p], p, row[best_correct], best_correct) ? 1 : 0;
  outcome.rank_of_best_correct = rank;
  outcome.correct = rank == 0;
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
  Evaluation result;
  result.queries = static_cast<std::size_t>(scores.rows());
  result.places = static_cast<std::size_t>(scores.cols());
  result.predictions.assign(result.queries, kNoPrediction);
  result.correct.assign(result.queries, false);

  std::vector<double> confidence(result.queries, -std::numeric_limits<double>::infinity());
  std::vector<std::size_t> hits_at_rank(kMaxRecallN, 0);  // hits_at_rank[r]: best correct place ranked r
  std::size_t correct_count = 0;
  // The scores of one query at a time, contiguous (the matrix is column-major).
  std::vector<double> row(result.places);
  for (std::size_t q = 0; q < result.queries; ++q) {
    if (!silent.empty() && silent[q]) {
      ++result.silent;
      continue;
    }
    Eigen::Map<Eigen::RowVectorXd>(row.data(), scores.cols()) = scores.row(static_cast<Eigen::Index>(q));
    const QueryOutcome outcome = rank_query(row, truth.correct_places(q));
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
  if (scores.size() == 0) fail_parameter("sequence_scores: score matrix is empty");
  const Eigen::Index queries = scores.rows();
  const Eigen::Index places = scores.cols();
  const double top = *std::max_element(scores.data(), scores.data() + scores.size());
  Eigen::MatrixXd result(queries, places);
  for (Eigen::Index p = 0; p < places; ++p) {
    for (Eigen::Index q = 0; q < queries; ++q) {
      const Eigen::Index pairs = std::min<Eigen::Index>({length, queries - q, places - p});
      double difference = 0.0;
      for (Eigen::Index k = 0; k < pairs; ++k) difference += top - scores(q + k, p + k);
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
    const std::size_t end = std::min(queries, q + static_cast<std::size_t>(length));
    bool all_silent = true;
    for (std::size_t k = q; k < end && all_silent; ++k) all_silent = silent[k];
    result[q] = all_silent;
  }
  return result;
}

}  // namespace neuroshard::ensemble
