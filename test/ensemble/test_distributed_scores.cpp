// Scoring in column blocks, as the ranks of a multi-process run do: rankings of blocks merged,
// sequence matching of blocks, and the placement of experts on ranks, against the whole matrix
// and hand-computed values.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/communicator.hpp"
#include "neuroshard/ensemble/distributed_scores.hpp"
#include "neuroshard/ensemble/expert_placement.hpp"
#include "neuroshard/ensemble/metrics.hpp"
#include "neuroshard/ensemble/ranked_places.hpp"

namespace neuroshard::ensemble {
namespace {

// Small integer scores: most queries have tied places, many of them across block boundaries.
Eigen::MatrixXd tied_scores(Eigen::Index queries, Eigen::Index places, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> value(0, 3);
  Eigen::MatrixXd scores(queries, places);
  for (Eigen::Index q = 0; q < queries; ++q)
    for (Eigen::Index p = 0; p < places; ++p) scores(q, p) = value(random);
  return scores;
}

// Column blocks of the given widths (a width of 0 is a rank without places).
std::vector<ScoreBlock> split(const Eigen::MatrixXd& scores, const std::vector<Eigen::Index>& widths) {
  std::vector<ScoreBlock> blocks;
  Eigen::Index first = 0;
  for (Eigen::Index w : widths) {
    blocks.push_back({scores.middleCols(first, w), static_cast<std::size_t>(first), static_cast<std::size_t>(scores.cols())});
    first += w;
  }
  return blocks;
}

void expect_same_ranking(const RankedPlaces& a, const RankedPlaces& b) {
  ASSERT_EQ(a.queries, b.queries);
  ASSERT_EQ(a.places, b.places);
  EXPECT_EQ(a.held, b.held);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.place, b.place);
}

TEST(RankedPlaces, OrderByScoreThenLowerPlace) {
  Eigen::MatrixXd scores(1, 5);
  scores << 1.0, 3.0, 2.0, 3.0, 1.0;
  const RankedPlaces r = rank_places(scores, 0, 5);
  ASSERT_EQ(r.held[0], 5u);
  EXPECT_EQ(std::vector<std::size_t>(r.places_of(0).begin(), r.places_of(0).end()),
            (std::vector<std::size_t>{1, 3, 2, 0, 4}));
  EXPECT_EQ(r.scores_of(0)[0], 3.0);
}

TEST(RankedPlaces, KeepsTheDepthBestOfManyPlaces) {
  const Eigen::MatrixXd scores = tied_scores(3, 200, 1);
  const RankedPlaces r = rank_places(scores, 0, 200);
  for (std::size_t q = 0; q < 3; ++q) {
    ASSERT_EQ(r.held[q], kRankingDepth);
    // Brute force: every place not kept ranks after the last kept one.
    const double last_score = r.scores_of(q).back();
    const std::size_t last_place = r.places_of(q).back();
    for (std::size_t p = 0; p < 200; ++p) {
      const bool kept = std::find(r.places_of(q).begin(), r.places_of(q).end(), p) != r.places_of(q).end();
      if (!kept) {
        EXPECT_TRUE(scores(q, p) < last_score || (scores(q, p) == last_score && p > last_place)) << q << " " << p;
      }
    }
  }
}

TEST(RankedPlaces, MergedBlocksRankLikeTheWholeMatrix) {
  const Eigen::MatrixXd scores = tied_scores(40, 61, 2);
  const RankedPlaces whole = rank_places(scores, 0, 61);
  for (const std::vector<Eigen::Index>& widths :
       std::vector<std::vector<Eigen::Index>>{{61}, {30, 31}, {10, 0, 20, 1, 30}, {1, 1, 59}, {0, 61, 0}}) {
    std::vector<RankedPlaces> parts;
    for (const ScoreBlock& b : split(scores, widths)) parts.push_back(rank_places(b.columns, b.first_place, b.places));
    expect_same_ranking(merge_rankings(parts), whole);
    std::reverse(parts.begin(), parts.end());  // the order of the parts does not matter
    expect_same_ranking(merge_rankings(parts), whole);
  }
}

TEST(RankedPlaces, EvaluationOfMergedBlocksIsTheEvaluationOfTheMatrix) {
  const Eigen::MatrixXd scores = tied_scores(50, 50, 3);
  const GroundTruth truth = GroundTruth::index_aligned(50, 50, 1);
  std::vector<bool> silent(50, false);
  silent[7] = silent[30] = true;
  std::vector<RankedPlaces> parts;
  for (const ScoreBlock& b : split(scores, {17, 0, 33})) parts.push_back(rank_places(b.columns, b.first_place, b.places));
  const Evaluation a = evaluate(merge_rankings(parts), truth, silent);
  const Evaluation b = evaluate(scores, truth, silent);
  EXPECT_GT(a.ties, 0u);
  EXPECT_EQ(a.predictions, b.predictions);
  EXPECT_EQ(a.ties, b.ties);
  EXPECT_EQ(a.recall_curve, b.recall_curve);
  EXPECT_EQ(a.pr_auc, b.pr_auc);
  EXPECT_EQ(a.silent, 2u);
}

TEST(RankedPlaces, RecordsRoundTripAndBadRecordsAreRefused) {
  const RankedPlaces r = rank_places(tied_scores(4, 9, 4), 3, 20);
  const std::string records = to_records(r);
  ASSERT_EQ(records.size(), 4 * kRankingRecordBytes);
  expect_same_ranking(ranked_places_from_records(records, 4, 20), r);
  EXPECT_THROW(ranked_places_from_records(records.substr(0, records.size() - 1), 4, 20), ParameterError);
  EXPECT_THROW(ranked_places_from_records(records, 4, 11), ParameterError);  // place 11 of 11
}

TEST(RankedPlaces, RecordsMergeLikeRankings) {
  // As a reduction over ranks merges them: pairwise, in any grouping.
  const Eigen::MatrixXd scores = tied_scores(30, 70, 9);
  const std::vector<ScoreBlock> blocks = split(scores, {20, 0, 25, 25});
  std::vector<std::string> records;
  for (const ScoreBlock& b : blocks) records.push_back(to_records(rank_places(b.columns, b.first_place, b.places)));
  std::string left = records[0], right = records[3];
  merge_ranking_records(records[1].data(), left.data(), 30);
  merge_ranking_records(records[2].data(), right.data(), 30);
  merge_ranking_records(left.data(), right.data(), 30);
  expect_same_ranking(ranked_places_from_records(right, 30, 70), rank_places(scores, 0, 70));
}

TEST(RankedPlaces, ANonFiniteScoreIsNamed) {
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(2, 3);
  scores(1, 2) = std::numeric_limits<double>::quiet_NaN();
  try {
    rank_places(scores, 10, 20);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("query 1, place 12"), std::string::npos) << e.what();
  }
}

TEST(SequenceBlocks, BlocksGiveTheColumnsOfTheWholeMatrixBitForBit) {
  const Eigen::MatrixXd scores = tied_scores(23, 31, 5) + 0.1 * tied_scores(23, 31, 6);
  const std::vector<int> lengths{1, 2, 4, 12};
  for (const std::vector<Eigen::Index>& widths :
       std::vector<std::vector<Eigen::Index>>{{31}, {15, 16}, {10, 0, 10, 10, 1}, {3, 3, 3, 22}}) {
    const std::vector<ScoreBlock> blocks = split(scores, widths);
    const double top = scores.maxCoeff();
    for (int length : lengths) {
      const Eigen::MatrixXd whole = sequence_scores(scores, length);
      for (const ScoreBlock& b : blocks) {
        const auto own = static_cast<std::size_t>(b.columns.cols());
        const auto reach = static_cast<Eigen::Index>(std::min<std::size_t>(own + length - 1, 31 - b.first_place));
        const Eigen::MatrixXd extended = scores.middleCols(static_cast<Eigen::Index>(b.first_place), reach);
        const Eigen::MatrixXd part = sequence_scores_of_block(extended, own, b.first_place, 31, top, length);
        EXPECT_EQ(part, whole.middleCols(static_cast<Eigen::Index>(b.first_place), b.columns.cols()))
            << "L = " << length << ", block at " << b.first_place;
      }
    }
  }
}

TEST(SequenceBlocks, ABlockWithoutItsReachIsRefused) {
  const Eigen::MatrixXd scores = tied_scores(5, 10, 7);
  EXPECT_THROW(sequence_scores_of_block(scores.leftCols(4), 4, 0, 10, scores.maxCoeff(), 3), ParameterError);
}

TEST(SequenceBlocks, OneProcessHoldsTheWholeMatrix) {
  const Eigen::MatrixXd scores = tied_scores(12, 14, 8);
  const std::vector<int> lengths{2, 5};
  const std::vector<ScoreBlock> result =
      sequence_blocks(serial_communicator(), {scores, 0, 14}, lengths);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_EQ(result[0].columns, sequence_scores(scores, 2));
  EXPECT_EQ(result[1].columns, sequence_scores(scores, 5));
}

TEST(ExpertPlacement, ContiguousRunsBalancedByWork) {
  const std::vector<double> equal{1, 1, 1, 1};
  EXPECT_EQ(place_experts(equal, 1), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(place_experts(equal, 2), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(place_experts(equal, 3), (std::vector<int>{0, 1, 1, 2}));
  // One heavy expert: the middles of the cumulative work are 1.5, 3.5, 4.5, 5.5 of 6.
  const std::vector<double> heavy_first{3, 1, 1, 1};
  EXPECT_EQ(place_experts(heavy_first, 2), (std::vector<int>{0, 1, 1, 1}));
  // A shorter last expert (the last block of a set), as in nordland-sw's test block.
  const std::vector<double> last_short{10, 10, 10, 4};
  EXPECT_EQ(place_experts(last_short, 2), (std::vector<int>{0, 0, 1, 1}));
  // More ranks than experts: some ranks hold none.
  const std::vector<double> two{1, 1};
  EXPECT_EQ(place_experts(two, 4), (std::vector<int>{1, 3}));
  EXPECT_TRUE(place_experts(std::vector<double>{}, 3).empty());
}

TEST(ExpertPlacement, EveryRanksWorkIsWithinOneExpertOfItsShare) {
  std::vector<double> work;
  for (int i = 0; i < 91; ++i) work.push_back(i == 90 ? 660.0 + 4522.0 : 1500.0 + 4522.0);
  for (int ranks : {2, 3, 7, 16, 64}) {
    const std::vector<int> rank = place_experts(work, ranks);
    std::vector<double> load(static_cast<std::size_t>(ranks), 0.0);
    for (std::size_t i = 0; i < work.size(); ++i) {
      if (i > 0) {
        EXPECT_GE(rank[i], rank[i - 1]);  // contiguous runs in expert order
      }
      load[static_cast<std::size_t>(rank[i])] += work[i];
    }
    double total = 0.0;
    for (double w : work) total += w;
    for (double l : load) EXPECT_LE(std::abs(l - total / ranks), 6022.0) << ranks << " ranks";
  }
}

TEST(ExpertPlacement, BadInputIsRefused) {
  const std::vector<double> work{1, 0};
  EXPECT_THROW(place_experts(work, 2), ParameterError);
  const std::vector<double> fine{1};
  EXPECT_THROW(place_experts(fine, 0), ParameterError);
}

TEST(Communicator, OneProcessIsRankZeroOfOne) {
  const Communicator& serial = serial_communicator();
  EXPECT_EQ(serial.rank(), 0);
  EXPECT_EQ(serial.size(), 1);
  EXPECT_EQ(serial.gather("abc"), std::vector<std::string>{"abc"});
  EXPECT_EQ(serial.broadcast("x"), "x");
  EXPECT_EQ(serial.max(2.5), 2.5);
  const std::vector<bool> silent{true, false};
  EXPECT_EQ(gather_silent(serial, silent), silent);
}

}  // namespace
}  // namespace neuroshard::ensemble
