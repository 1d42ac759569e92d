// normalise_incoming scales each target's incoming weights to sum to the total, keeping their
// ratios; a target without input weight is left alone.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "../support/input_probe.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::InputProbe;

// A deterministic 30 x 6 weight matrix in [0.003, 0.303) with per-synapse delays; column 4 is
// all zero.
SynapseMatrix example_matrix(std::vector<float>& original) {
  RandomStream rng(3, {1});
  std::vector<Synapse> synapses;
  for (Index i = 0; i < 30; ++i)
    for (Index j = 0; j < 6; ++j) {
      const float w = j == 4 ? 0.f : float(0.3 * (rng.uniform() + 0.01));
      synapses.push_back({i, j, w, std::uint16_t(rng.next_u64() % 100)});
    }
  SynapseMatrix m(30, 6, synapses);
  original.assign(m.weights().begin(), m.weights().end());
  return m;
}

TEST(WeightNormalisation, ColumnSumsEqualTheTotalAndRatiosAreKept) {
  std::vector<float> before;
  SynapseMatrix m = example_matrix(before);
  std::vector<double> sums_before;
  for (Index j = 0; j < 6; ++j) sums_before.push_back(incoming_sum(m, j));
  ASSERT_GT(sums_before[0], 1.0);
  normalise_incoming(m, 78.0);
  for (Index j = 0; j < 6; ++j) {
    if (j == 4) {
      EXPECT_EQ(incoming_sum(m, j), 0.0);
      continue;
    }
    // 30 float weights, each rounded once: the sum is within 30 half-ulps of 78 (relative).
    EXPECT_NEAR(incoming_sum(m, j), 78.0, 78.0 * 30 * 0.6e-7) << "target " << j;
    const double scale = 78.0 / sums_before[j];
    for (std::uint32_t k : m.column(j))
      EXPECT_FLOAT_EQ(m.weights()[k], float(before[k] * scale)) << "synapse " << k;
  }
  // Normalising again changes nothing beyond rounding.
  const std::vector<float> once(m.weights().begin(), m.weights().end());
  normalise_incoming(m, 78.0);
  for (std::size_t k = 0; k < once.size(); ++k) EXPECT_FLOAT_EQ(m.weights()[k], once[k]);
}

// A dense matrix with one delay per source is normalised row by row (vectorised); the result must
// be the bits of the general path, which the same weights take with delays that reorder the rows.
TEST(WeightNormalisation, DenseRowsGiveTheBitsOfTheGeneralPath) {
  RandomStream rng(9, {2});
  std::vector<Synapse> dense, reordered;
  for (Index i = 0; i < 50; ++i)
    for (Index j = 0; j < 37; ++j) {
      const float w = float(0.3 * (rng.uniform() + 0.01));
      dense.push_back({i, j, w, std::uint16_t(i % 7)});
      reordered.push_back({i, j, w, std::uint16_t((i + j) % 7)});
    }
  SynapseMatrix rows(50, 37, dense), general(50, 37, reordered);
  ASSERT_TRUE(rows.dense_rows());
  ASSERT_FALSE(general.dense_rows());
  normalise_incoming(rows, 78.0);
  normalise_incoming(general, 78.0);
  for (Index j = 0; j < 37; ++j) {
    const auto a = rows.column(j), b = general.column(j);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(rows.weights()[a[i]]), std::bit_cast<std::uint32_t>(general.weights()[b[i]]))
          << "source " << i << ", target " << j;
  }
}

TEST(WeightNormalisation, ProjectionDeliversTheNormalisedWeights) {
  // Every source fires at step 0 through zero delays: each target receives exactly its column sum.
  Partition p;
  SpikeListSource::Parameters all_fire;
  for (Index i = 0; i < 20; ++i) all_fire.spikes.push_back({0.0, i});
  auto& source = p.add_population<SpikeListSource>("source", 20, all_fire);
  auto& probe = p.add_population<InputProbe>("probe", 3);
  Eigen::MatrixXf w(20, 3);
  for (Eigen::Index i = 0; i < 20; ++i)
    for (Eigen::Index j = 0; j < 3; ++j) w(i, j) = float(0.01 * (i + 1) * (j + 1));
  auto& projection = p.connect(source, probe, "in", Dense{w});
  normalise_incoming(projection.matrix(), 78.0);
  auto& in = p.monitor_state(probe, "in", {0, 1, 2});
  p.step();
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(in.at(0, j), 78.0, 1e-4) << "target " << j;
}

}  // namespace
