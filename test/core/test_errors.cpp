// Invalid input to the engine raises ParameterError naming the parameter and the bad value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../support/error_message.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using ::testing::AllOf;
using ::testing::HasSubstr;

using test_support::message_of;

TEST(EngineErrors, TimeStepMustBePositive) {
  EXPECT_THAT(message_of<ParameterError>([] { Partition p({.dt_ms = 0.0}); }),
              AllOf(HasSubstr("dt_ms"), HasSubstr("got 0")));
  EXPECT_THAT(message_of<ParameterError>([] { Partition p({.dt_ms = -0.1}); }),
              AllOf(HasSubstr("dt_ms"), HasSubstr("-0.1")));
  EXPECT_THAT(message_of<ParameterError>([] { Partition p({.dt_ms = std::nan("")}); }),
              AllOf(HasSubstr("dt_ms"), HasSubstr("nan")));
  EXPECT_THAT(message_of<ParameterError>([] { TimeGrid t(-2.5); }), AllOf(HasSubstr("dt_ms"), HasSubstr("-2.5")));
}

TEST(EngineErrors, QueueLengthAndDurationsMustBeNonNegative) {
  EXPECT_THAT(message_of<ParameterError>([] { Partition p({.max_delay_ms = -1.5}); }),
              AllOf(HasSubstr("max_delay_ms"), HasSubstr("-1.5")));
  Partition p;
  EXPECT_THAT(message_of<ParameterError>([&] { p.run(-3.0); }), AllOf(HasSubstr("duration_ms"), HasSubstr("-3")));
  EXPECT_EQ(p.now(), 0);
}

TEST(EngineErrors, PopulationOfSizeZero) {
  Partition p;
  EXPECT_THAT(message_of<ParameterError>([&] { p.add_population<LifCond>("empty", 0); }),
              AllOf(HasSubstr("'empty'"), HasSubstr("size"), HasSubstr("got 0")));
  EXPECT_TRUE(p.populations().empty());
}

TEST(EngineErrors, DuplicatePopulationNames) {
  Partition p;
  p.add_population<LifCond>("exc", 3);
  EXPECT_THAT(message_of<ParameterError>([&] { p.add_population<LifCondAdaptive>("exc", 4); }),
              AllOf(HasSubstr("'exc'"), HasSubstr("twice")));
  EXPECT_EQ(p.populations().size(), 1u);
}

TEST(EngineErrors, UnknownPopulationName) {
  Partition p;
  p.add_population<LifCond>("exc", 3);
  EXPECT_THAT(message_of<ParameterError>([&] { p.population("inh"); }), HasSubstr("'inh'"));
  EXPECT_EQ(&p.population("exc"), p.populations()[0].get());
}

TEST(EngineErrors, UnknownInputPortNamesThePortAndTheKnownOnes) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 2);
  auto& target = p.add_population<LifCond>("target", 2);
  EXPECT_THAT(message_of<ParameterError>([&] { p.connect(source, target, "g_e", OneToOne{1.0f}); }),
              AllOf(HasSubstr("'g_e'"), HasSubstr("'target'"), HasSubstr("lif_cond"), HasSubstr("ge, gi")));
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "i_syn", Dense{Eigen::MatrixXf::Ones(2, 2)}); }),
              HasSubstr("'i_syn'"));
  EXPECT_TRUE(p.projections().empty());
}

TEST(EngineErrors, UnknownMonitorVariableAndNeuronOutOfRange) {
  Partition p;
  auto& exc = p.add_population<LifCondAdaptive>("exc", 4);
  EXPECT_THAT(message_of<ParameterError>([&] { p.monitor_state(exc, "vm", {0}); }),
              AllOf(HasSubstr("'vm'"), HasSubstr("variable"), HasSubstr("v, ge, gi, theta, timer")));
  EXPECT_THAT(message_of<ParameterError>([&] { p.monitor_state(exc, "v", {1, 4}); }),
              AllOf(HasSubstr("neuron 4"), HasSubstr("< 4")));
}

TEST(EngineErrors, DelayLongerThanTheQueue) {
  Partition p({.dt_ms = 0.1, .max_delay_ms = 10.0});
  auto& source = p.add_population<SpikeListSource>("source", 2);
  auto& target = p.add_population<LifCond>("target", 2);
  EXPECT_THAT(message_of<ParameterError>([&] { p.connect(source, target, "ge", AllToAllButSelf{1.0f, 12.5}); }),
              AllOf(HasSubstr("12.5 ms"), HasSubstr("max_delay_ms = 10")));
}

TEST(EngineErrors, ProjectionAcrossPartitions) {
  Partition a, b;
  auto& source = a.add_population<SpikeListSource>("source", 2);
  auto& target = b.add_population<LifCond>("target", 2);
  EXPECT_THAT(message_of<ParameterError>([&] { a.connect(source, target, "ge", OneToOne{1.0f}); }),
              AllOf(HasSubstr("source -> target"), HasSubstr("partition")));
}

TEST(EngineErrors, SynapseMatrixIndicesOutOfRange) {
  const std::vector<Synapse> bad_source{{0, 1, 1.f, 0}, {3, 0, 1.f, 0}};
  EXPECT_THAT(message_of<ParameterError>([&] { SynapseMatrix(3, 2, bad_source); }),
              AllOf(HasSubstr("source 3"), HasSubstr("< 3")));
  const std::vector<Synapse> bad_target{{0, 2, 1.f, 0}};
  EXPECT_THAT(message_of<ParameterError>([&] { SynapseMatrix(3, 2, bad_target); }),
              AllOf(HasSubstr("target 2"), HasSubstr("< 2")));
}

TEST(EngineErrors, MatrixProjectionOfTheWrongShape) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 3);
  auto& target = p.add_population<LifCond>("target", 2);
  const std::vector<Synapse> synapses{{0, 0, 1.f, 0}};
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { MatrixProjection<> projection(source, target, "ge", SynapseMatrix(2, 2, synapses)); }),
              AllOf(HasSubstr("2x2"), HasSubstr("expected 3x2")));
}

}  // namespace
