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

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
void put_all(std::string& out, const std::vector<T>& values) {
  out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    T value;
    take(&value, sizeof(T));
    return value;
  }
  template <typename T>
  void get_all(std::vector<T>& values) {
    take(values.data(), values.size() * sizeof(T));
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void take(void* to, std::size_t n) {
    if (bytes_.size() - at_ < n) fail_parameter("ranked places: message of {} bytes is truncated", bytes_.size());
    std::memcpy(to, bytes_.data() + at_, n);
    at_ += n;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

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

std::string to_bytes(const RankedPlaces& ranked) {
  std::string out;
  put(out, static_cast<std::uint64_t>(ranked.queries));
  put(out, static_cast<std::uint64_t>(ranked.places));
  put_all(out, ranked.held);
  put_all(out, ranked.score);
  put_all(out, ranked.place);
  return out;
}

RankedPlaces ranked_places_from_bytes(std::string_view bytes) {
  Reader in(bytes);
  const auto queries = in.get<std::uint64_t>();
  const auto places = in.get<std::uint64_t>();
  if (queries > bytes.size()) fail_parameter("ranked places: {} queries in a message of {} bytes", queries, bytes.size());
  RankedPlaces ranked = empty_ranking(queries, places);
  in.get_all(ranked.held);
  in.get_all(ranked.score);
  in.get_all(ranked.place);
  if (!in.done()) fail_parameter("ranked places: {} bytes do not hold {} queries", bytes.size(), queries);
  for (std::size_t q = 0; q < queries; ++q)
    if (ranked.held[q] > kRankingDepth) fail_parameter("ranked places: query {} holds {} places", q, ranked.held[q]);
  return ranked;
}

}  // namespace neuroshard::ensemble
