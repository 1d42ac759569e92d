// dense_weights gives a projection's weights as the sources x targets matrix they were built
// from, whatever the order the synapse matrix keeps them in (by delay within each row).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "../support/error_message.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Distinct weights and delays that differ within every row, so a row's storage order (by delay)
// is not its target order.
Eigen::MatrixXf distinct_weights(Eigen::Index sources, Eigen::Index targets) {
  Eigen::MatrixXf w(sources, targets);
  for (Eigen::Index s = 0; s < sources; ++s)
    for (Eigen::Index j = 0; j < targets; ++j) w(s, j) = 0.01f * static_cast<float>(1 + s * targets + j);
  return w;
}
Eigen::MatrixXf shuffled_delays(Eigen::Index sources, Eigen::Index targets) {
  Eigen::MatrixXf d(sources, targets);
  for (Eigen::Index s = 0; s < sources; ++s)
    for (Eigen::Index j = 0; j < targets; ++j) d(s, j) = 0.1f * static_cast<float>((7 * j + 3 * s) % targets);
  return d;
}

TEST(DenseWeights, GiveBackTheMatrixADenseProjectionWasBuiltFrom) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 5);
  auto& target = p.add_population<LifCond>("target", 6);
  const Eigen::MatrixXf w = distinct_weights(5, 6);
  auto& projection = p.connect(source, target, "ge", Dense{w, shuffled_delays(5, 6)}, TraceStdp{});
  EXPECT_EQ(dense_weights(projection.matrix()), w);
  // The storage order is not row-major: reading it so would scramble the weights.
  const auto stored = projection.matrix().weights();
  const Eigen::MatrixXf row_major =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(stored.data(), 5, 6);
  EXPECT_NE(row_major, w);
}

TEST(DenseWeights, FollowTheWeightsAsTheyChange) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 4);
  auto& target = p.add_population<LifCond>("target", 3);
  auto& projection = p.connect(source, target, "ge", Dense{distinct_weights(4, 3), shuffled_delays(4, 3)});
  normalise_incoming(projection.matrix(), 2.0);
  const Eigen::MatrixXf w = dense_weights(projection.matrix());
  for (Eigen::Index j = 0; j < 3; ++j) EXPECT_FLOAT_EQ(w.col(j).sum(), 2.f) << "target " << j;
  for (std::uint32_t k = 0; k < projection.matrix().size(); ++k)
    EXPECT_EQ(w(projection.matrix().source(k), projection.matrix().target(k)), projection.matrix().weights()[k]);
}

TEST(DenseWeights, HoldZeroWhereASparseProjectionHasNoSynapse) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 3);
  auto& target = p.add_population<LifCond>("target", 4);
  // 0 -> {3, 1}, 1 -> {}, 2 -> {0}
  auto& projection = p.connect(source, target, "ge", Sparse{{0, 2, 2, 3}, {3, 1, 0}, {0.5f, 0.25f, 0.75f}, {0.3f, 0.f, 0.1f}});
  Eigen::MatrixXf expected = Eigen::MatrixXf::Zero(3, 4);
  expected(0, 3) = 0.5f;
  expected(0, 1) = 0.25f;
  expected(2, 0) = 0.75f;
  EXPECT_EQ(dense_weights(projection.matrix()), expected);
}

TEST(DenseWeights, RefuseAPairWithTwoSynapses) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 2);
  auto& target = p.add_population<LifCond>("target", 2);
  auto& projection = p.connect(source, target, "ge", Sparse{{0, 2, 2}, {1, 1}, {0.5f, 0.25f}, {0.1f, 0.2f}});
  EXPECT_THAT(test_support::message_of<ParameterError>([&] { (void)dense_weights(projection.matrix()); }),
              AllOf(HasSubstr("source 0"), HasSubstr("target 1"), HasSubstr("more than one synapse")));
}

}  // namespace
