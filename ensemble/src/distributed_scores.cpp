#include "neuroshard/ensemble/distributed_scores.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {
namespace {

// Consecutive score columns from `first_place` on.
struct Columns {
  std::size_t first_place = 0;
  Eigen::MatrixXd values;
};

std::string to_bytes(const Columns& c) {
  const std::uint64_t header[] = {static_cast<std::uint64_t>(c.values.rows()), static_cast<std::uint64_t>(c.values.cols()),
                                  c.first_place};
  std::string out(reinterpret_cast<const char*>(header), sizeof(header));
  out.append(reinterpret_cast<const char*>(c.values.data()), static_cast<std::size_t>(c.values.size()) * sizeof(double));
  return out;
}

Columns columns_from_bytes(const std::string& bytes, Eigen::Index queries) {
  if (bytes.empty()) return {0, Eigen::MatrixXd(queries, 0)};  // from beyond the last rank
  std::uint64_t header[3];
  if (bytes.size() < sizeof(header)) fail_parameter("score columns: message of {} bytes is truncated", bytes.size());
  std::memcpy(header, bytes.data(), sizeof(header));
  const std::size_t values = header[0] * header[1];
  if (header[0] != static_cast<std::uint64_t>(queries) || bytes.size() != sizeof(header) + values * sizeof(double))
    fail_parameter("score columns: {} bytes do not hold {} x {} scores", bytes.size(), queries, header[1]);
  Columns c{header[2], Eigen::MatrixXd(queries, static_cast<Eigen::Index>(header[1]))};
  std::memcpy(c.values.data(), bytes.data() + sizeof(header), values * sizeof(double));
  return c;
}

// The first `count` columns of a block (from place `first_place`) followed by those of `after`.
Columns leading(const Eigen::MatrixXd& block, std::size_t first_place, const Columns& after, std::size_t count) {
  const auto from_block = std::min<Eigen::Index>(block.cols(), static_cast<Eigen::Index>(count));
  const auto from_after = std::min<Eigen::Index>(after.values.cols(), static_cast<Eigen::Index>(count) - from_block);
  Columns c{from_block > 0 ? first_place : after.first_place, Eigen::MatrixXd(block.rows(), from_block + from_after)};
  c.values.leftCols(from_block) = block.leftCols(from_block);
  c.values.rightCols(from_after) = after.values.leftCols(from_after);
  return c;
}

}  // namespace

RankedPlaces gather_ranking(const Communicator& comm, const ScoreBlock& block) {
  const auto queries = static_cast<std::size_t>(block.columns.rows());
  const std::string merged = comm.reduce(to_records(rank_places(block.columns, block.first_place, block.places)),
                                         kRankingRecordBytes, &merge_ranking_records);
  if (!comm.is_root()) return {};
  return ranked_places_from_records(merged, queries, block.places);
}

std::vector<bool> gather_silent(const Communicator& comm, const std::vector<bool>& silent) {
  // One byte a query, 1 when silent; merged by AND.
  const auto both = [](const char* from, char* into, std::size_t count) {
    for (std::size_t q = 0; q < count; ++q) into[q] = static_cast<char>(into[q] != 0 && from[q] != 0);
  };
  const std::string merged = comm.reduce(std::string(silent.begin(), silent.end()), 1, both);
  if (!comm.is_root()) return {};
  std::vector<bool> all(silent.size());
  for (std::size_t q = 0; q < all.size(); ++q) all[q] = merged[q] != 0;
  return all;
}

std::vector<ScoreBlock> sequence_blocks(const Communicator& comm, const ScoreBlock& block, std::span<const int> lengths) {
  const int longest = lengths.empty() ? 1 : *std::max_element(lengths.begin(), lengths.end());
  const auto own = static_cast<std::size_t>(block.columns.cols());
  const double local_top =
      own == 0 ? -std::numeric_limits<double>::infinity() : block.columns.maxCoeff();
  const double top = comm.max(local_top);
  // The windows of this block reach the next longest - 1 places, held by the next ranks: each
  // rank passes the first of its columns down to the previous rank, followed by those it got
  // from above, until every rank has what it needs (one exchange, unless some ranks hold fewer
  // places than that).
  const std::size_t wanted = static_cast<std::size_t>(std::max(longest, 1) - 1);
  const std::size_t reach = own == 0 ? 0 : std::min(own + wanted, block.places - block.first_place);
  const Eigen::Index queries = block.columns.rows();
  Columns ahead{0, Eigen::MatrixXd(queries, 0)};
  for (int round = 0; round < comm.size(); ++round) {
    ahead = columns_from_bytes(comm.shift_down(to_bytes(leading(block.columns, block.first_place, ahead, wanted))), queries);
    const bool short_of_reach = own + static_cast<std::size_t>(ahead.values.cols()) < reach;
    if (comm.max(short_of_reach ? 1.0 : 0.0) == 0.0) break;
  }
  if (reach > own && ahead.first_place != block.first_place + own)
    fail_parameter("sequence matching: the places after {} come from place {}", block.first_place + own, ahead.first_place);
  if (own + static_cast<std::size_t>(ahead.values.cols()) < reach)
    fail_parameter("sequence matching: no rank holds place {} of {}", block.first_place + own + ahead.values.cols(),
                   block.places);
  Eigen::MatrixXd extended(queries, static_cast<Eigen::Index>(std::max(reach, own)));
  extended.leftCols(static_cast<Eigen::Index>(own)) = block.columns;
  extended.rightCols(static_cast<Eigen::Index>(std::max(reach, own) - own)) =
      ahead.values.leftCols(static_cast<Eigen::Index>(std::max(reach, own) - own));
  std::vector<ScoreBlock> result;
  for (int length : lengths)
    result.push_back({own == 0 ? Eigen::MatrixXd(block.columns.rows(), 0)
                               : sequence_scores_of_block(extended, own, block.first_place, block.places, top, length),
                      block.first_place, block.places});
  return result;
}

}  // namespace neuroshard::ensemble
