#pragma once
// The best-ranked places of every query: all that evaluate() needs from a score matrix. Places
// rank by score, high to low, equal scores by the lower place index (metrics.hpp); kept are the
// first kRankingDepth of them, enough for the prediction, its tie, R@N for every reported N and
// the confidence of the precision-recall sweep. Rankings of disjoint column blocks of one matrix
// merge into the ranking of the whole matrix, so the blocks can be scored apart (by other
// processes) and evaluated as one, with the same result.
#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/ensemble/metrics.hpp"

namespace neuroshard::ensemble {

inline constexpr std::size_t kRankingDepth = kMaxRecallN;

struct RankedPlaces {
  std::size_t queries = 0;
  std::size_t places = 0;         // places of the whole matrix
  std::vector<std::size_t> held;  // per query: entries kept, min(kRankingDepth, places ranked)
  std::vector<double> score;      // queries x kRankingDepth: the q-th row starts at q * kRankingDepth
  std::vector<std::size_t> place;  // global place index of each entry

  std::span<const double> scores_of(std::size_t q) const { return {score.data() + q * kRankingDepth, held[q]}; }
  std::span<const std::size_t> places_of(std::size_t q) const { return {place.data() + q * kRankingDepth, held[q]}; }
};

// Ranks the columns of `scores`, which are places first_place .. first_place + cols - 1 of a
// matrix of `places` places (first_place = 0 and places = cols for a whole matrix; a block may
// have no column). Throws ParameterError for a score that is not finite, naming its query and place.
RankedPlaces rank_places(const Eigen::MatrixXd& scores, std::size_t first_place, std::size_t places);

// The ranking of the whole matrix from the rankings of its disjoint column blocks (any order).
// Throws ParameterError when the parts disagree in queries or places.
RankedPlaces merge_rankings(std::span<const RankedPlaces> parts);

// A ranking as one fixed-size record per query (entries held, scores, places), for sending to
// another process: records of two rankings of the same queries merge record by record.
inline constexpr std::size_t kRankingRecordBytes = 8 + kRankingDepth * 16;
std::string to_records(const RankedPlaces& ranked);
// Throws ParameterError when the bytes are not `queries` valid records.
RankedPlaces ranked_places_from_records(std::string_view records, std::size_t queries, std::size_t places);
// into[i] = the merged ranking of from[i] and into[i], for `count` records (associative and commutative).
void merge_ranking_records(const char* from, char* into, std::size_t count);

}  // namespace neuroshard::ensemble
