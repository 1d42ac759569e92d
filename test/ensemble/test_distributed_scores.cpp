// Scoring in column blocks, as the ranks of a multi-process run do: rankings of blocks merged,
// sequence matching of blocks (alone and exchanged between ranks run as threads), and the
// placement of experts on ranks, against the whole matrix and hand-computed values.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <barrier>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <string_view>
#include <thread>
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

// The ranks of one run as threads of this process: the collective operations of a Communicator
// between them, each a meeting of every rank at a barrier.
class ThreadWorld {
 public:
  explicit ThreadWorld(int size) : size_(size), meeting_(size), slots_(static_cast<std::size_t>(size)) {}

  // Runs body(rank's communicator) on one thread a rank; rethrows the failure that came first
  // (those of the other ranks, going on without the failed one, may follow from it).
  template <typename Body>
  void run(Body body) {
    std::mutex guard;
    std::exception_ptr first_failure;
    std::vector<std::thread> threads;
    for (int r = 0; r < size_; ++r)
      threads.emplace_back([&, r] {
        try {
          body(static_cast<const Communicator&>(Rank(*this, r)));
        } catch (...) {
          {
            const std::lock_guard<std::mutex> lock(guard);
            if (!first_failure) first_failure = std::current_exception();
          }
          meeting_.arrive_and_drop();  // the others go on without this rank rather than wait for it
        }
      });
    for (std::thread& t : threads) t.join();
    if (first_failure) std::rethrow_exception(first_failure);
  }

 private:
  class Rank final : public Communicator {
   public:
    Rank(ThreadWorld& world, int rank) : world_(world), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return world_.size_; }
    std::vector<std::string> all_gather(std::string_view bytes) const override {
      world_.slots_[static_cast<std::size_t>(rank_)] = std::string(bytes);
      world_.meeting_.arrive_and_wait();
      std::vector<std::string> all = world_.slots_;
      world_.meeting_.arrive_and_wait();
      return all;
    }
    std::vector<std::string> gather(std::string_view bytes) const override {
      std::vector<std::string> all = all_gather(bytes);
      return rank_ == 0 ? all : std::vector<std::string>{};
    }
    std::string reduce(std::string_view records, std::size_t record_bytes, RecordMerge merge) const override {
      const std::vector<std::string> all = all_gather(records);
      if (rank_ != 0) return {};
      std::string merged = all[0];
      for (std::size_t r = 1; r < all.size(); ++r) merge(all[r].data(), merged.data(), merged.size() / record_bytes);
      return merged;
    }
    std::string shift_down(std::string_view bytes) const override {
      const std::vector<std::string> all = all_gather(bytes);
      return rank_ + 1 < world_.size_ ? all[static_cast<std::size_t>(rank_ + 1)] : std::string();
    }
    std::string shift_up(std::string_view bytes) const override {
      const std::vector<std::string> all = all_gather(bytes);
      return rank_ > 0 ? all[static_cast<std::size_t>(rank_ - 1)] : std::string();
    }
    std::string broadcast(std::string_view bytes) const override { return all_gather(bytes)[0]; }
    double max(double value) const override {
      double largest = value;
      const std::string_view mine(reinterpret_cast<const char*>(&value), sizeof value);
      for (const std::string& bytes : all_gather(mine)) {
        double other = 0.0;
        std::memcpy(&other, bytes.data(), sizeof other);
        largest = std::max(largest, other);
      }
      return largest;
    }
    [[noreturn]] void abort(int) const override { std::abort(); }

   private:
    ThreadWorld& world_;
    int rank_;
  };

  int size_;
  std::barrier<> meeting_;
  std::vector<std::string> slots_;
};

// Blocks of integer scores plus a tenth of others: most sums are rounded, so the order of the
// additions shows.
Eigen::MatrixXd rounded_scores() { return tied_scores(23, 31, 5) + 0.1 * tied_scores(23, 31, 6); }

// Splits of the 31 places of rounded_scores: one block; two; ranks without places; blocks shorter
// than the longest window (L = 12), whose window reaches over several previous blocks.
const std::vector<std::vector<Eigen::Index>> kSplits{{31},         {15, 16},           {10, 0, 10, 10, 1},
                                                     {3, 3, 3, 22}, {1, 1, 1, 1, 1, 26}, {0, 31, 0},
                                                     {20, 2, 2, 7}};

TEST(SequenceBlocks, BlocksGiveTheColumnsOfTheWholeMatrixBitForBit) {
  const Eigen::MatrixXd scores = rounded_scores();
  const std::vector<int> lengths{1, 2, 4, 12, 40};
  const double top = scores.maxCoeff(), bottom = scores.minCoeff();
  for (const std::vector<Eigen::Index>& widths : kSplits) {
    const std::vector<ScoreBlock> blocks = split(scores, widths);
    for (int length : lengths) {
      const Eigen::MatrixXd whole = sequence_scores(scores, length);
      for (const ScoreBlock& b : blocks) {
        // The min(L - 1, first_place) places before the block, then its own.
        const auto first = static_cast<Eigen::Index>(b.first_place);
        const Eigen::Index before = std::min<Eigen::Index>(length - 1, first);
        const Eigen::MatrixXd extended = scores.middleCols(first - before, before + b.columns.cols());
        const Eigen::MatrixXd part = sequence_scores_of_block(extended, static_cast<std::size_t>(b.columns.cols()),
                                                              b.first_place, 31, top, bottom, length);
        EXPECT_EQ(part, whole.middleCols(first, b.columns.cols())) << "L = " << length << ", block at " << first;
      }
    }
  }
}

TEST(SequenceBlocks, ABlockWithoutTheColumnsBeforeItIsRefused) {
  const Eigen::MatrixXd scores = tied_scores(5, 10, 7);
  const double top = scores.maxCoeff(), bottom = scores.minCoeff();
  // Places 4 .. 6 with L = 3 need places 2 and 3 first: 5 columns, not the block's 3.
  try {
    sequence_scores_of_block(scores.middleCols(4, 3), 3, 4, 10, top, bottom, 3);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 5 columns for L = 3"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(sequence_scores_of_block(scores.middleCols(2, 5), 3, 4, 10, top, bottom, 3));
  // The first block has nothing before it.
  EXPECT_NO_THROW(sequence_scores_of_block(scores.leftCols(4), 4, 0, 10, top, bottom, 3));
  EXPECT_THROW(sequence_scores_of_block(scores.leftCols(6), 4, 0, 10, top, bottom, 3), ParameterError);
  EXPECT_THROW(sequence_scores_of_block(scores.middleCols(6, 4), 3, 8, 10, top, bottom, 3), ParameterError);  // past 10
  EXPECT_THROW(sequence_scores_of_block(scores.leftCols(4), 4, 0, 10, bottom - 1, bottom, 3), ParameterError);
  EXPECT_THROW(sequence_scores_of_block(scores.leftCols(4), 4, 0, 10, top, bottom, 0), ParameterError);
}

TEST(SequenceBlocks, OneProcessHoldsTheWholeMatrix) {
  const Eigen::MatrixXd scores = tied_scores(12, 14, 8);
  const std::vector<int> lengths{2, 5};
  const std::vector<ScoreBlock> result =
      sequence_blocks(serial_communicator(), {scores, 0, 14}, lengths);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_EQ(result[0].columns, sequence_scores(scores, 2));
  EXPECT_EQ(result[1].columns, sequence_scores(scores, 5));
  const std::vector<int> zero{3, 0};
  EXPECT_THROW(sequence_blocks(serial_communicator(), {scores, 0, 14}, zero), ParameterError);
}

TEST(SequenceBlocks, RanksGetTheColumnsBeforeTheirBlocksFromThePreviousRanks) {
  // As the ranks of a run: each holds one block, the windows reach into the previous ranks'
  // blocks (over several ranks when they are short), and the maximum and minimum are global.
  const Eigen::MatrixXd scores = rounded_scores();
  const std::vector<int> lengths{1, 3, 12};
  for (const std::vector<Eigen::Index>& widths : kSplits) {
    const std::vector<ScoreBlock> blocks = split(scores, widths);
    std::vector<std::vector<ScoreBlock>> results(blocks.size());
    RankedPlaces ranking;
    ThreadWorld world(static_cast<int>(blocks.size()));
    world.run([&](const Communicator& comm) {
      const auto r = static_cast<std::size_t>(comm.rank());
      results[r] = sequence_blocks(comm, blocks[r], lengths);
      RankedPlaces merged = gather_ranking(comm, results[r][2]);
      if (comm.is_root()) ranking = std::move(merged);
    });
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      const Eigen::MatrixXd whole = sequence_scores(scores, lengths[i]);
      for (std::size_t r = 0; r < blocks.size(); ++r) {
        ASSERT_EQ(results[r].size(), lengths.size());
        EXPECT_EQ(results[r][i].first_place, blocks[r].first_place);
        EXPECT_EQ(results[r][i].places, 31u);
        EXPECT_EQ(results[r][i].columns, whole.middleCols(static_cast<Eigen::Index>(blocks[r].first_place),
                                                          blocks[r].columns.cols()))
            << "L = " << lengths[i] << ", rank " << r << " of " << blocks.size();
      }
    }
    expect_same_ranking(ranking, rank_places(sequence_scores(scores, 12), 0, 31));
  }
}

TEST(GatherSimilarity, RanksColumnsMakeTheWholeMatrixOnRankZero) {
  // Every split, ranks without places included, gives rank 0 the similarity of the whole matrix,
  // the silent queries -inf; the other ranks get nothing.
  const Eigen::MatrixXd scores = rounded_scores();
  std::vector<bool> silent(23, false);
  silent[4] = silent[17] = true;
  const SimilarityMatrix whole = similarity_matrix(scores, silent);
  for (const std::vector<Eigen::Index>& widths : kSplits) {
    const std::vector<ScoreBlock> blocks = split(scores, widths);
    std::vector<SimilarityMatrix> gathered(blocks.size());
    ThreadWorld world(static_cast<int>(blocks.size()));
    world.run([&](const Communicator& comm) {
      const auto r = static_cast<std::size_t>(comm.rank());
      gathered[r] = gather_similarity(comm, blocks[r], comm.is_root() ? silent : std::vector<bool>{});
    });
    EXPECT_EQ(gathered[0].places, 31u);
    EXPECT_EQ(gathered[0].queries, 23u);
    EXPECT_EQ(gathered[0].values, whole.values);
    for (std::size_t r = 1; r < blocks.size(); ++r) EXPECT_TRUE(gathered[r].values.empty());
  }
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
  EXPECT_EQ(serial.shift_up("x"), "");  // no rank below or above
  EXPECT_EQ(serial.shift_down("x"), "");
  const std::vector<bool> silent{true, false};
  EXPECT_EQ(gather_silent(serial, silent), silent);
}

}  // namespace
}  // namespace neuroshard::ensemble
