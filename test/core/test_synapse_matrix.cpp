// SynapseMatrix layout: rows grouped by (source, delay) in increasing delay, targets in their
// given order inside a group, and a column view listing each target's synapses by source.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>
#include <vector>

#include "neuroshard/core/synapse_matrix.hpp"

namespace {

using namespace neuroshard;

using Key = std::tuple<Index, Index, float, std::uint16_t>;  // source, target, weight, delay

std::vector<Key> keys_of(const std::vector<Synapse>& synapses) {
  std::vector<Key> k;
  for (const Synapse& s : synapses) k.emplace_back(s.source, s.target, s.weight, s.delay_steps);
  std::sort(k.begin(), k.end());
  return k;
}

// Given in no particular order: source 1 has no synapse, (0 -> 2) exists twice with different
// delays, (2 -> 1) twice with the same delay.
const std::vector<Synapse> kSynapses{
    {2, 3, 0.9f, 4}, {0, 2, 0.1f, 3}, {0, 0, 0.2f, 0}, {2, 1, 0.3f, 0}, {0, 3, 0.4f, 3},
    {2, 0, 0.5f, 2}, {0, 2, 0.6f, 0}, {2, 1, 0.7f, 0}, {3, 2, 0.8f, 1}, {0, 1, 1.0f, 3},
};

class SynapseMatrixLayout : public ::testing::Test {
 protected:
  SynapseMatrix m{4, 4, kSynapses};
};

TEST_F(SynapseMatrixLayout, KeepsEverySynapseOnce) {
  EXPECT_EQ(m.sources(), 4u);
  EXPECT_EQ(m.targets(), 4u);
  EXPECT_EQ(m.size(), kSynapses.size());
  EXPECT_EQ(m.max_delay_steps(), 4);
  std::vector<Synapse> stored;
  for (std::uint32_t k = 0; k < m.size(); ++k) stored.push_back({m.source(k), m.target(k), m.weights()[k], m.delay(k)});
  EXPECT_EQ(keys_of(stored), keys_of(kSynapses));
}

TEST_F(SynapseMatrixLayout, RowsAreContiguousAndGroupedByIncreasingDelay) {
  EXPECT_EQ(m.row_begin(0), 0u);
  for (Index s = 0; s < 4; ++s) {
    EXPECT_EQ(m.row_begin(s), m.group_begin(s, 0));
    EXPECT_EQ(m.row_end(s), m.group_end(s, m.max_delay_steps()));
    if (s + 1 < 4) {
      EXPECT_EQ(m.row_end(s), m.row_begin(s + 1));
    }
    const auto offsets = m.group_offsets(s);
    ASSERT_EQ(offsets.size(), std::size_t(m.max_delay_steps()) + 2);
    EXPECT_EQ(offsets.back(), m.row_end(s));
    for (Step d = 0; d <= m.max_delay_steps(); ++d) {
      EXPECT_EQ(offsets[std::size_t(d)], m.group_begin(s, d));
      if (d > 0) {
        EXPECT_EQ(m.group_begin(s, d), m.group_end(s, d - 1));
      }
      for (std::uint32_t k = m.group_begin(s, d); k < m.group_end(s, d); ++k) {
        EXPECT_EQ(m.source(k), s) << "synapse " << k;
        EXPECT_EQ(m.delay(k), d) << "synapse " << k;
      }
    }
  }
  EXPECT_EQ(m.row_end(3), m.size());
  EXPECT_EQ(m.row_begin(1), m.row_end(1)) << "source 1 has no synapse";
}

TEST_F(SynapseMatrixLayout, GroupsHoldTheExpectedTargetsInTheGivenOrder) {
  const auto targets = [&](Index s, Step d) {
    std::vector<std::pair<Index, float>> t;
    for (std::uint32_t k = m.group_begin(s, d); k < m.group_end(s, d); ++k) t.emplace_back(m.target(k), m.weights()[k]);
    return t;
  };
  using V = std::vector<std::pair<Index, float>>;
  EXPECT_EQ(targets(0, 0), (V{{0, 0.2f}, {2, 0.6f}}));
  EXPECT_EQ(targets(0, 3), (V{{2, 0.1f}, {3, 0.4f}, {1, 1.0f}}));  // order of the input list, not sorted
  EXPECT_EQ(targets(0, 1), V{});
  EXPECT_EQ(targets(2, 0), (V{{1, 0.3f}, {1, 0.7f}}));
  EXPECT_EQ(targets(2, 2), (V{{0, 0.5f}}));
  EXPECT_EQ(targets(2, 4), (V{{3, 0.9f}}));
  EXPECT_EQ(targets(3, 1), (V{{2, 0.8f}}));
  // target_ids() is the same array the delivery loop walks.
  for (std::uint32_t k = 0; k < m.size(); ++k) EXPECT_EQ(m.target_ids()[k], m.target(k));
}

TEST_F(SynapseMatrixLayout, ColumnsListEachTargetsSynapsesBySource) {
  std::size_t listed = 0;
  for (Index j = 0; j < 4; ++j) {
    const auto column = m.column(j);
    listed += column.size();
    std::size_t expected = 0;
    for (const Synapse& s : kSynapses) expected += s.target == j;
    EXPECT_EQ(column.size(), expected) << "target " << j;
    for (std::size_t i = 0; i < column.size(); ++i) {
      EXPECT_EQ(m.target(column[i]), j);
      if (i > 0) {
        EXPECT_LE(m.source(column[i - 1]), m.source(column[i])) << "target " << j;
      }
    }
  }
  EXPECT_EQ(listed, m.size());
  // Target 2: 0 -> 2 (delay 0, 0.6), 0 -> 2 (delay 3, 0.1), 3 -> 2 (0.8).
  std::vector<float> w;
  for (std::uint32_t k : m.column(2)) w.push_back(m.weights()[k]);
  EXPECT_EQ(w, (std::vector<float>{0.6f, 0.1f, 0.8f}));
}

TEST_F(SynapseMatrixLayout, WeightsAreWritableInPlace) {
  for (std::uint32_t k : m.column(1)) m.weights()[k] = 5.f;
  for (std::uint32_t k = 0; k < m.size(); ++k) EXPECT_EQ(m.weights()[k] == 5.f, m.target(k) == 1) << "synapse " << k;
}

TEST(SynapseMatrix, DenseRowsMeansEveryTargetOnceInTargetOrder) {
  const auto build = [](auto delay_of, bool skip_one) {
    std::vector<Synapse> synapses;
    for (Index i = 0; i < 4; ++i)
      for (Index j = 0; j < 5; ++j)
        if (!(skip_one && i == 2 && j == 3)) synapses.push_back({i, j, 1.f, delay_of(i, j)});
    return SynapseMatrix(4, 5, synapses);
  };
  const auto one_delay = [](Index, Index) { return std::uint16_t{2}; };
  const auto per_source = [](Index i, Index) { return std::uint16_t(i * 3); };
  const auto per_synapse = [](Index, Index j) { return std::uint16_t(4 - j); };  // reverses each row
  EXPECT_TRUE(build(one_delay, false).dense_rows());
  EXPECT_TRUE(build(per_source, false).dense_rows());
  EXPECT_FALSE(build(per_synapse, false).dense_rows());
  EXPECT_FALSE(build(one_delay, true).dense_rows());
  EXPECT_FALSE(SynapseMatrix(3, 2, std::vector<Synapse>{}).dense_rows());
  // As many synapses as a dense matrix, each row in target order, but source 0 holds two copies of
  // its one synapse and source 2 none: the rows are not whole.
  EXPECT_FALSE(SynapseMatrix(3, 1, std::vector<Synapse>{{0, 0, 1.f, 0}, {0, 0, 2.f, 0}, {1, 0, 4.f, 0}}).dense_rows());
}

TEST(SynapseMatrix, EmptyMatrix) {
  SynapseMatrix m(3, 2, std::vector<Synapse>{});
  EXPECT_EQ(m.size(), 0u);
  EXPECT_EQ(m.max_delay_steps(), 0);
  for (Index s = 0; s < 3; ++s) EXPECT_EQ(m.row_begin(s), m.row_end(s));
  for (Index j = 0; j < 2; ++j) EXPECT_TRUE(m.column(j).empty());
}

}  // namespace
