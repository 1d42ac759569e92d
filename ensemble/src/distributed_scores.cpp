#include "neuroshard/ensemble/distributed_scores.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {
namespace {

// The first `count` columns of a block, with the place of the first, as bytes.
std::string leading_columns(const ScoreBlock& block, std::size_t count) {
  const std::uint64_t header[] = {static_cast<std::uint64_t>(block.columns.rows()), count, block.first_place};
  std::string out(reinterpret_cast<const char*>(header), sizeof(header));
  const Eigen::MatrixXd lead = block.columns.leftCols(static_cast<Eigen::Index>(count));
  out.append(reinterpret_cast<const char*>(lead.data()), static_cast<std::size_t>(lead.size()) * sizeof(double));
  return out;
}

struct Columns {
  std::size_t first_place = 0;
  Eigen::MatrixXd values;
};

Columns columns_from_bytes(const std::string& bytes) {
  std::uint64_t header[3];
  if (bytes.size() < sizeof(header)) fail_parameter("score columns: message of {} bytes is truncated", bytes.size());
  std::memcpy(header, bytes.data(), sizeof(header));
  const std::size_t values = header[0] * header[1];
  if (bytes.size() != sizeof(header) + values * sizeof(double))
    fail_parameter("score columns: {} bytes do not hold {} x {} scores", bytes.size(), header[0], header[1]);
  Columns c{header[2], Eigen::MatrixXd(static_cast<Eigen::Index>(header[0]), static_cast<Eigen::Index>(header[1]))};
  std::memcpy(c.values.data(), bytes.data() + sizeof(header), values * sizeof(double));
  return c;
}

}  // namespace

RankedPlaces gather_ranking(const Communicator& comm, const ScoreBlock& block) {
  const std::vector<std::string> parts = comm.gather(to_bytes(rank_places(block.columns, block.first_place, block.places)));
  if (!comm.is_root()) return {};
  std::vector<RankedPlaces> rankings;
  for (const std::string& part : parts) rankings.push_back(ranked_places_from_bytes(part));
  return merge_rankings(rankings);
}

std::vector<bool> gather_silent(const Communicator& comm, const std::vector<bool>& silent) {
  const std::vector<std::string> parts = comm.gather(std::string(silent.begin(), silent.end()));
  if (!comm.is_root()) return {};
  std::vector<bool> all(silent.size(), true);
  for (const std::string& part : parts) {
    if (part.size() != silent.size())
      fail_parameter("silent queries: a rank answered {} queries, this one {}", part.size(), silent.size());
    for (std::size_t q = 0; q < all.size(); ++q) all[q] = all[q] && part[q] != 0;
  }
  return all;
}

std::vector<ScoreBlock> sequence_blocks(const Communicator& comm, const ScoreBlock& block, std::span<const int> lengths) {
  const int longest = lengths.empty() ? 1 : *std::max_element(lengths.begin(), lengths.end());
  const auto own = static_cast<std::size_t>(block.columns.cols());
  const double local_top =
      own == 0 ? -std::numeric_limits<double>::infinity() : block.columns.maxCoeff();
  const double top = comm.max(local_top);
  // The windows of this block reach the next longest - 1 places, held by the next ranks.
  const std::size_t wanted = static_cast<std::size_t>(std::max(longest, 1) - 1);
  const std::vector<std::string> leads = comm.all_gather(leading_columns(block, std::min(wanted, own)));
  std::vector<Columns> parsed;
  for (const std::string& bytes : leads) parsed.push_back(columns_from_bytes(bytes));
  const std::size_t reach = own == 0 ? 0 : std::min(own + wanted, block.places - block.first_place);
  Eigen::MatrixXd extended(block.columns.rows(), static_cast<Eigen::Index>(reach));
  extended.leftCols(static_cast<Eigen::Index>(own)) = block.columns;
  std::size_t filled = own;
  while (filled < reach) {
    bool found = false;
    for (const Columns& lead : parsed) {
      if (lead.values.cols() == 0 || lead.first_place != block.first_place + filled) continue;
      const auto n = std::min(static_cast<std::size_t>(lead.values.cols()), reach - filled);
      extended.middleCols(static_cast<Eigen::Index>(filled), static_cast<Eigen::Index>(n)) =
          lead.values.leftCols(static_cast<Eigen::Index>(n));
      filled += n;
      found = true;
      break;
    }
    if (!found) fail_parameter("sequence matching: no rank holds place {} of {}", block.first_place + filled, block.places);
  }
  std::vector<ScoreBlock> result;
  for (int length : lengths)
    result.push_back({own == 0 ? Eigen::MatrixXd(block.columns.rows(), 0)
                               : sequence_scores_of_block(extended, own, block.first_place, block.places, top, length),
                      block.first_place, block.places});
  return result;
}

}  // namespace neuroshard::ensemble
