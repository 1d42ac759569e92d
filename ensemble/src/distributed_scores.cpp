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
  if (c.values.size() > 0)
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
  if (values > 0)  // an empty matrix has no storage to copy into
    std::memcpy(c.values.data(), bytes.data() + sizeof(header), values * sizeof(double));
  return c;
}

// The last `count` columns of those of `before` followed by a block (from place `first_place`).
Columns trailing(const Columns& before, const Eigen::MatrixXd& block, std::size_t first_place, std::size_t count) {
  const auto from_block = std::min<Eigen::Index>(block.cols(), static_cast<Eigen::Index>(count));
  const auto from_before = std::min<Eigen::Index>(before.values.cols(), static_cast<Eigen::Index>(count) - from_block);
  const std::size_t first = from_before > 0
                                ? before.first_place + static_cast<std::size_t>(before.values.cols() - from_before)
                                : first_place + static_cast<std::size_t>(block.cols() - from_block);
  Columns c{first, Eigen::MatrixXd(block.rows(), from_before + from_block)};
  c.values.leftCols(from_before) = before.values.rightCols(from_before);
  c.values.rightCols(from_block) = block.rightCols(from_block);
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

SimilarityMatrix gather_similarity(const Communicator& comm, const ScoreBlock& block, const std::vector<bool>& silent) {
  // Each rank sends its first place and its columns; rank 0 assembles the whole matrix, whose
  // float32 form depends on every score (similarity_matrix keeps their order).
  std::string bytes(sizeof(std::uint64_t), '\0');
  const std::uint64_t first = block.first_place;
  std::memcpy(bytes.data(), &first, sizeof first);
  bytes.append(reinterpret_cast<const char*>(block.columns.data()),
               static_cast<std::size_t>(block.columns.size()) * sizeof(double));
  const std::vector<std::string> parts = comm.gather(bytes);
  if (!comm.is_root()) return {};
  const Eigen::Index queries = block.columns.rows();
  const std::size_t column_bytes = static_cast<std::size_t>(queries) * sizeof(double);
  Eigen::MatrixXd whole(queries, static_cast<Eigen::Index>(block.places));
  std::vector<bool> covered(block.places, false);
  for (const std::string& part : parts) {
    std::uint64_t from = 0;
    if (part.size() < sizeof from || (column_bytes > 0 && (part.size() - sizeof from) % column_bytes != 0))
      fail_parameter("similarity: a message of {} bytes does not hold columns of {} queries", part.size(), queries);
    std::memcpy(&from, part.data(), sizeof from);
    const std::size_t columns = column_bytes == 0 ? 0 : (part.size() - sizeof from) / column_bytes;
    if (from + columns > block.places)
      fail_parameter("similarity: places {}..{} lie outside the {} places", from, from + columns, block.places);
    for (std::size_t c = 0; c < columns; ++c) {
      if (covered[from + c]) fail_parameter("similarity: place {} comes from two ranks", from + c);
      covered[from + c] = true;
    }
    if (columns > 0)
      std::memcpy(whole.col(static_cast<Eigen::Index>(from)).data(), part.data() + sizeof from, columns * column_bytes);
  }
  for (std::size_t p = 0; p < block.places; ++p)
    if (!covered[p]) fail_parameter("similarity: no rank holds place {} of {}", p, block.places);
  return similarity_matrix(whole, silent);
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
  for (int length : lengths)  // refused on every rank alike, before any exchange
    if (length < 1) fail_parameter("sequence matching: sequence length L = {}, expected >= 1", length);
  const int longest = lengths.empty() ? 1 : *std::max_element(lengths.begin(), lengths.end());
  const auto own = static_cast<std::size_t>(block.columns.cols());
  const double infinity = std::numeric_limits<double>::infinity();
  const double top = comm.max(own == 0 ? -infinity : block.columns.maxCoeff());
  const double bottom = -comm.max(own == 0 ? -infinity : -block.columns.minCoeff());
  // The windows of this block reach back the previous longest - 1 places, held by the previous
  // ranks: each rank passes the last of its columns up to the next rank, preceded by those it got
  // from below, until every rank has what it needs (one exchange, unless some ranks hold fewer
  // places than that).
  const std::size_t wanted = static_cast<std::size_t>(std::max(longest, 1) - 1);
  const std::size_t needed = own == 0 ? 0 : std::min(wanted, block.first_place);
  const Eigen::Index queries = block.columns.rows();
  Columns behind{block.first_place, Eigen::MatrixXd(queries, 0)};
  for (int round = 0; round < comm.size(); ++round) {
    behind = columns_from_bytes(comm.shift_up(to_bytes(trailing(behind, block.columns, block.first_place, wanted))),
                                queries);
    const bool short_of_reach = static_cast<std::size_t>(behind.values.cols()) < needed;
    if (comm.max(short_of_reach ? 1.0 : 0.0) == 0.0) break;
  }
  const auto held = static_cast<std::size_t>(behind.values.cols());
  if (held < needed)
    fail_parameter("sequence matching: no rank holds place {} of {} (the block from place {} needs the {} places "
                   "before it)",
                   block.first_place - held - 1, block.places, block.first_place, needed);
  if (needed > 0 && behind.first_place + held != block.first_place)
    fail_parameter("sequence matching: the places before {} come from places {}..{}", block.first_place,
                   behind.first_place, behind.first_place + held - 1);
  Eigen::MatrixXd extended(queries, static_cast<Eigen::Index>(needed + own));
  extended.leftCols(static_cast<Eigen::Index>(needed)) = behind.values.rightCols(static_cast<Eigen::Index>(needed));
  extended.rightCols(static_cast<Eigen::Index>(own)) = block.columns;
  std::vector<ScoreBlock> result;
  for (int length : lengths) {
    if (own == 0) {
      result.push_back({Eigen::MatrixXd(queries, 0), block.first_place, block.places});
      continue;
    }
    // The window of L reaches back min(L - 1, first_place) places: the last of those held.
    const std::size_t before = std::min(static_cast<std::size_t>(length - 1), block.first_place);
    result.push_back({sequence_scores_of_block(extended.rightCols(static_cast<Eigen::Index>(before + own)), own,
                                               block.first_place, block.places, top, bottom, length),
                      block.first_place, block.places});
  }
  return result;
}

}  // namespace neuroshard::ensemble
