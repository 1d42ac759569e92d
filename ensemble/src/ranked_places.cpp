#include "neuroshard/ensemble/ranked_places.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {
namespace {

bool ranks_before(double score_a, std::size_t a, double score_b, std::size_t b) {
  return score_a > score_b || (score_a == score_b && a < b);
}

RankedPlaces empty_ranking(std::size_t queries, std::size_t places) {
  RankedPlaces r;
  r.queries = queries;
  r.places = places;
  r.held.assign(queries, 0);
  r.score.assign(queries * kRankingDepth, 0.0);
  r.place.assign(queries * kRankingDepth, 0);
  return r;
}

// Inserts (s, p) into the sorted first `held` entries of a row of kRankingDepth, dropping the
// last one when the row is full and (s, p) ranks before it.
void insert(double* scores, std::size_t* places, std::size_t& held, double s, std::size_t p) {
  if (held == kRankingDepth && !ranks_before(s, p, scores[held - 1], places[held - 1])) return;
  std::size_t i = held < kRankingDepth ? held++ : kRankingDepth - 1;
  for (; i > 0 && ranks_before(s, p, scores[i - 1], places[i - 1]); --i) {
    scores[i] = scores[i - 1];
    places[i] = places[i - 1];
  }
  scores[i] = s;
  places[i] = p;
}

// One query's record: entries held, then kRankingDepth scores, then kRankingDepth places.
struct Record {
  std::uint64_t held;
  double score[kRankingDepth];
  std::uint64_t place[kRankingDepth];
};
static_assert(sizeof(Record) == kRankingRecordBytes);

}  // namespace

RankedPlaces rank_places(const Eigen::MatrixXd& scores, std::size_t first_place, std::size_t places) {
  const auto queries = static_cast<std::size_t>(scores.rows());
  const auto columns = static_cast<std::size_t>(scores.cols());
  if (first_place + columns > places)
    fail_parameter("rank_places: columns {}..{} lie outside the {} places", first_place, first_place + columns, places);
  RankedPlaces ranked = empty_ranking(queries, places);
  if (!scores.allFinite())
    for (Eigen::Index p = 0; p < scores.cols(); ++p)
      for (Eigen::Index q = 0; q < scores.rows(); ++q)
        if (!std::isfinite(scores(q, p)))
          fail_parameter("evaluate: score of query {}, place {} is {}", q, first_place + std::size_t(p), scores(q, p));
  // One query at a time, its scores contiguous (the matrix is column-major).
  std::vector<double> row(columns);
  for (std::size_t q = 0; q < queries; ++q) {
    Eigen::Map<Eigen::RowVectorXd>(row.data(), scores.cols()) = scores.row(static_cast<Eigen::Index>(q));
    double* s = ranked.score.data() + q * kRankingDepth;
    std::size_t* p = ranked.place.data() + q * kRankingDepth;
    for (std::size_t c = 0; c < columns; ++c) insert(s, p, ranked.held[q], row[c], first_place + c);
  }
  return ranked;
}

RankedPlaces merge_rankings(std::span<const RankedPlaces> parts) {
  if (parts.empty()) fail_parameter("merge_rankings: no ranking to merge");
  RankedPlaces merged = empty_ranking(parts.front().queries, parts.front().places);
  for (const RankedPlaces& part : parts) {
    if (part.queries != merged.queries || part.places != merged.places)
      fail_parameter("merge_rankings: a ranking of {} queries x {} places among rankings of {} x {}", part.queries,
                     part.places, merged.queries, merged.places);
    for (std::size_t q = 0; q < merged.queries; ++q) {
      double* s = merged.score.data() + q * kRankingDepth;
      std::size_t* p = merged.place.data() + q * kRankingDepth;
      const auto scores = part.scores_of(q);
      const auto places = part.places_of(q);
      for (std::size_t i = 0; i < scores.size(); ++i) insert(s, p, merged.held[q], scores[i], places[i]);
    }
  }
  return merged;
}

std::string to_records(const RankedPlaces& ranked) {
  std::string out(ranked.queries * kRankingRecordBytes, '\0');
  for (std::size_t q = 0; q < ranked.queries; ++q) {
    Record r{};
    r.held = ranked.held[q];
    for (std::size_t i = 0; i < ranked.held[q]; ++i) {
      r.score[i] = ranked.score[q * kRankingDepth + i];
      r.place[i] = ranked.place[q * kRankingDepth + i];
    }
    std::memcpy(out.data() + q * kRankingRecordBytes, &r, sizeof(r));
  }
  return out;
}

RankedPlaces ranked_places_from_records(std::string_view records, std::size_t queries, std::size_t places) {
  if (records.size() != queries * kRankingRecordBytes)
    fail_parameter("ranked places: {} bytes are not the records of {} queries", records.size(), queries);
  RankedPlaces ranked = empty_ranking(queries, places);
  for (std::size_t q = 0; q < queries; ++q) {
    Record r;
    std::memcpy(&r, records.data() + q * kRankingRecordBytes, sizeof(r));
    if (r.held > kRankingDepth) fail_parameter("ranked places: query {} holds {} places", q, r.held);
    ranked.held[q] = r.held;
    for (std::size_t i = 0; i < r.held; ++i) {
      if (r.place[i] >= places) fail_parameter("ranked places: query {} ranks place {} of {}", q, r.place[i], places);
      ranked.score[q * kRankingDepth + i] = r.score[i];
      ranked.place[q * kRankingDepth + i] = r.place[i];
    }
  }
  return ranked;
}

void merge_ranking_records(const char* from, char* into, std::size_t count) {
  for (std::size_t q = 0; q < count; ++q) {
    Record a, b;
    std::memcpy(&a, from + q * kRankingRecordBytes, sizeof(a));
    std::memcpy(&b, into + q * kRankingRecordBytes, sizeof(b));
    std::size_t held = std::min<std::size_t>(b.held, kRankingDepth);
    std::size_t places[kRankingDepth];
    for (std::size_t i = 0; i < held; ++i) places[i] = b.place[i];
    for (std::size_t i = 0; i < std::min<std::size_t>(a.held, kRankingDepth); ++i)
      insert(b.score, places, held, a.score[i], a.place[i]);
    b.held = held;
    for (std::size_t i = 0; i < held; ++i) b.place[i] = places[i];
    std::memcpy(into + q * kRankingRecordBytes, &b, sizeof(b));
  }
}

}  // namespace neuroshard::ensemble
