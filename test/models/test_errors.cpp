// Invalid model, plasticity and connectivity parameters raise ParameterError naming the
// parameter and the bad value (and, for populations, which population).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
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

// A parameter, a way to set it on the model's Parameters, and bad values to try.
template <class Model>
struct BadParameter {
  const char* name;
  std::function<void(typename Model::Parameters&, double)> set;
  std::vector<std::pair<double, const char*>> values;  // value and how the message prints it
};

template <class Model>
void expect_each_rejected(const std::vector<BadParameter<Model>>& cases) {
  for (const auto& c : cases)
    for (const auto& [value, printed] : c.values) {
      typename Model::Parameters params;
      c.set(params, value);
      Partition p;
      EXPECT_THAT(message_of<ParameterError>([&] { p.add_population<Model>("pop", 3, params); }),
                  AllOf(HasSubstr(c.name), HasSubstr(printed), HasSubstr("'pop'"), HasSubstr(Model::name)))
          << c.name << " = " << value;
    }
}

const std::vector<std::pair<double, const char*>> kNonPositive{{-5.0, "-5"}, {0.0, "got 0"}};

TEST(ModelErrors, LifCondTimeConstants) {
  using P = LifCond::Parameters;
  expect_each_rejected<LifCond>({
      {"tau_m_ms", [](P& p, double v) { p.tau_m_ms = v; }, kNonPositive},
      {"tau_ge_ms", [](P& p, double v) { p.tau_ge_ms = v; }, kNonPositive},
      {"tau_gi_ms", [](P& p, double v) { p.tau_gi_ms = v; }, kNonPositive},
      {"refractory_ms", [](P& p, double v) { p.refractory_ms = v; }, {{-2.0, "-2"}}},
  });
}

TEST(ModelErrors, LifCondAdaptiveTimeConstants) {
  using P = LifCondAdaptive::Parameters;
  expect_each_rejected<LifCondAdaptive>({
      {"tau_m_ms", [](P& p, double v) { p.tau_m_ms = v; }, kNonPositive},
      {"tau_ge_ms", [](P& p, double v) { p.tau_ge_ms = v; }, kNonPositive},
      {"tau_gi_ms", [](P& p, double v) { p.tau_gi_ms = v; }, kNonPositive},
      {"tau_theta_ms", [](P& p, double v) { p.tau_theta_ms = v; }, {{-1e7, "-10000000"}, {0.0, "got 0"}}},
      {"refractory_ms", [](P& p, double v) { p.refractory_ms = v; }, {{-5.0, "-5"}}},
      {"timer_rate", [](P& p, double v) { p.timer_rate = v; }, {{-0.1, "-0.1"}, {0.0, "got 0"}}},
      {"timer_threshold_ms", [](P& p, double v) { p.timer_threshold_ms = v; }, {{-5.0, "-5"}}},
      {"theta_plus_mv", [](P& p, double v) { p.theta_plus_mv = v; }, {{-0.05, "-0.05"}}},
  });
}

TEST(ModelErrors, LifCurrTimeConstants) {
  using P = LifCurr::Parameters;
  expect_each_rejected<LifCurr>({
      {"tau_m_ms", [](P& p, double v) { p.tau_m_ms = v; }, kNonPositive},
      {"tau_syn_ms", [](P& p, double v) { p.tau_syn_ms = v; }, kNonPositive},
      {"r_m_mohm", [](P& p, double v) { p.r_m_mohm = v; }, {{-10.0, "-10"}}},
      {"refractory_ms", [](P& p, double v) { p.refractory_ms = v; }, {{-2.0, "-2"}}},
  });
  // The exponential integrator takes the same validation.
  expect_each_rejected<LifCurr>({
      {"tau_m_ms", [](P& p, double v) { p.membrane = Integration::Exponential, p.tau_m_ms = v; }, kNonPositive},
  });
}

TEST(ModelErrors, EulerTimeConstantShorterThanTheStep) {
  LifCond::Parameters p;
  p.tau_gi_ms = 0.05;  // dt = 0.1 ms
  Partition partition;
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCond>("inh", 2, p); }),
              AllOf(HasSubstr("tau_gi_ms"), HasSubstr("0.05"), HasSubstr("dt = 0.1"), HasSubstr("Exponential")));
  p.conductances = Integration::Exponential;  // exact decay: fine
  EXPECT_NO_THROW(partition.add_population<LifCond>("inh", 2, p));
}

// A time constant equal to dt makes the forward-Euler factor 1 - dt / tau exactly 0: refused as a
// shorter one is, naming the parameter, for every variable the shipped models step by Euler.
TEST(ModelErrors, EulerTimeConstantEqualToTheStep) {
  Partition partition;  // dt = 0.1 ms
  const auto equal_to_dt = [](const char* name) {
    return AllOf(HasSubstr(name), HasSubstr("= 0.1 ms equals dt = 0.1 ms"), HasSubstr("would be 0"));
  };
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCond>("inh", 2, {.tau_gi_ms = 0.1}); }),
              AllOf(equal_to_dt("tau_gi_ms"), HasSubstr("'inh'"), HasSubstr("Exponential")));
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCond>("inh", 2, {.tau_ge_ms = 0.1}); }),
              equal_to_dt("tau_ge_ms"));
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCond>("inh", 2, {.tau_m_ms = 0.1}); }),
              equal_to_dt("tau_m_ms"));
  EXPECT_THAT(
      message_of<ParameterError>([&] { partition.add_population<LifCondAdaptive>("exc", 2, {.tau_m_ms = 0.1}); }),
      equal_to_dt("tau_m_ms"));
  EXPECT_THAT(
      message_of<ParameterError>([&] { partition.add_population<LifCondAdaptive>("exc", 2, {.tau_theta_ms = 0.1}); }),
      equal_to_dt("tau_theta_ms"));
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCurr>("curr", 2, {.tau_m_ms = 0.1}); }),
              AllOf(equal_to_dt("tau_m_ms"), HasSubstr("'curr'")));
  // The exact decay has no such factor: fine at tau = dt.
  EXPECT_NO_THROW(partition.add_population<LifCond>("exact", 2, {.tau_gi_ms = 0.1, .conductances = Integration::Exponential}));
  EXPECT_NO_THROW(partition.add_population<LifCurr>("exact_curr", 2, {.tau_syn_ms = 0.1}));  // synapse: Exponential
  // Just above dt, Euler is allowed.
  EXPECT_NO_THROW(partition.add_population<LifCond>("slower", 2, {.tau_gi_ms = 0.1000001}));
  // Asked for by name, tau = dt is a one-step pulse: the factor 0. Otherwise the method is Euler.
  EXPECT_NO_THROW(partition.add_population<LifCond>("pulse", 2, {.tau_gi_ms = 0.1, .conductances = Integration::EulerOrPulse}));
  EXPECT_EQ(decay_factor(Integration::EulerOrPulse, 0.1, 0.1, "tau_gi_ms"), 0.0);
  EXPECT_EQ(decay_factor(Integration::EulerOrPulse, 0.5, 0.1, "tau_gi_ms"), decay_factor(Integration::Euler, 0.5, 0.1, "tau_gi_ms"));
  EXPECT_THAT(message_of<ParameterError>([] { decay_factor(Integration::EulerOrPulse, 0.05, 0.1, "tau_gi_ms"); }),
              AllOf(HasSubstr("tau_gi_ms"), HasSubstr("shorter than dt")));
}

TEST(ModelErrors, MembraneTimeConstantShorterThanTheStep) {
  // The conductance membranes are stepped by forward Euler whatever the conductances' method.
  Partition partition;  // dt = 0.1 ms
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCond>("inh", 2, {.tau_m_ms = 0.06}); }),
              AllOf(HasSubstr("tau_m_ms"), HasSubstr("0.06"), HasSubstr("dt = 0.1")));
  EXPECT_THAT(
      message_of<ParameterError>([&] { partition.add_population<LifCondAdaptive>("exc", 2, {.tau_m_ms = 0.06}); }),
      AllOf(HasSubstr("tau_m_ms"), HasSubstr("0.06"), HasSubstr("dt = 0.1")));
  // theta decays by forward Euler too: a factor 1 - dt / tau_theta below zero would flip its sign.
  EXPECT_THAT(
      message_of<ParameterError>([&] { partition.add_population<LifCondAdaptive>("exc", 2, {.tau_theta_ms = 0.05}); }),
      AllOf(HasSubstr("tau_theta_ms"), HasSubstr("0.05"), HasSubstr("dt = 0.1")));
}

TEST(ModelErrors, DurationsBeyondWhatANeuronCanCount) {
  Partition partition;  // dt = 0.1 ms: 3e8 ms is 3e9 steps, beyond 32 bits
  EXPECT_THAT(message_of<ParameterError>([&] { partition.add_population<LifCond>("inh", 2, {.refractory_ms = 3e8}); }),
              AllOf(HasSubstr("refractory_ms"), HasSubstr("300000000"), HasSubstr("'inh'")));
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { partition.add_population<LifCondAdaptive>("exc", 2, {.timer_threshold_ms = 2e7}); }),
              AllOf(HasSubstr("timer_threshold_ms"), HasSubstr("20000000"), HasSubstr("'exc'")));
  EXPECT_THAT(message_of<ParameterError>([&] { partition.run(INFINITY); }), AllOf(HasSubstr("inf"), HasSubstr("ms")));
  EXPECT_THAT(message_of<ParameterError>([&] { Partition bad({.dt_ms = INFINITY}); }),
              AllOf(HasSubstr("dt_ms"), HasSubstr("inf")));
}

TEST(ModelErrors, StdpTimeConstantTooLongToTabulate) {
  Partition p;
  auto& source = p.add_population<SpikeListSource>("source", 2);
  auto& target = p.add_population<LifCond>("target", 2);
  EXPECT_THAT(message_of<ParameterError>([&] {
                p.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(2, 2)},
                          TraceStdp{TraceStdp::Parameters{.tau_post2_ms = 1e7}});
              }),
              AllOf(HasSubstr("tau_post2_ms"), HasSubstr("10000000"), HasSubstr("at most 100000")));
}

TEST(ModelErrors, StdpParameters) {
  using P = TraceStdp::Parameters;
  const std::vector<std::pair<const char*, std::function<void(P&, double)>>> taus{
      {"tau_pre_ms", [](P& p, double v) { p.tau_pre_ms = v; }},
      {"tau_post1_ms", [](P& p, double v) { p.tau_post1_ms = v; }},
      {"tau_post2_ms", [](P& p, double v) { p.tau_post2_ms = v; }},
  };
  for (const auto& [name, set] : taus)
    for (const auto& [value, printed] : kNonPositive) {
      P p;
      set(p, value);
      EXPECT_THAT(message_of<ParameterError>([&] { TraceStdp rule(p); }), AllOf(HasSubstr(name), HasSubstr(printed)))
          << name << " = " << value;
    }
  P p;
  p.nu_pre = -1e-4;
  EXPECT_THAT(message_of<ParameterError>([&] { TraceStdp rule(p); }), AllOf(HasSubstr("nu_pre"), HasSubstr("-0.0001")));
  p = {};
  p.nu_post = -0.01;
  EXPECT_THAT(message_of<ParameterError>([&] { TraceStdp rule(p); }), AllOf(HasSubstr("nu_post"), HasSubstr("-0.01")));
  p = {};
  p.w_min = 0.8;
  p.w_max = 0.2;
  EXPECT_THAT(message_of<ParameterError>([&] { TraceStdp rule(p); }),
              AllOf(HasSubstr("w_min = 0.8"), HasSubstr("w_max = 0.2")));
}

class ConnectivityErrors : public ::testing::Test {
 protected:
  Partition p;
  PopulationBase& source = p.add_population<SpikeListSource>("source", 3);
  PopulationBase& target = p.add_population<LifCond>("target", 4);
  PopulationBase& other = p.add_population<LifCond>("other", 3);
};

TEST_F(ConnectivityErrors, DenseWeightsOfTheWrongShape) {
  EXPECT_THAT(message_of<ParameterError>([&] { p.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(4, 3)}); }),
              AllOf(HasSubstr("weights"), HasSubstr("4x3"), HasSubstr("expected 3x4"), HasSubstr("source -> target")));
}

TEST_F(ConnectivityErrors, DenseDelaysOfTheWrongShape) {
  EXPECT_THAT(message_of<ParameterError>([&] {
                p.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(3, 4), Eigen::MatrixXf::Zero(3, 3)});
              }),
              AllOf(HasSubstr("delays_ms"), HasSubstr("3x3"), HasSubstr("expected 3x4")));
}

TEST_F(ConnectivityErrors, NegativeDelay) {
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(3, 4), {}, -1.0}); }),
              AllOf(HasSubstr("delay_ms"), HasSubstr("-1")));
  Eigen::MatrixXf delays = Eigen::MatrixXf::Zero(3, 4);
  delays(2, 1) = -0.5f;
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Dense{Eigen::MatrixXf::Ones(3, 4), delays}); }),
              AllOf(HasSubstr("delays_ms(2, 1)"), HasSubstr("-0.5"), HasSubstr("source -> target")));
  EXPECT_THAT(message_of<ParameterError>([&] {
                p.connect(source, target, "ge", Sparse{{0, 1, 2, 3}, {0, 1, 2}, {1.f, 1.f, 1.f}, {0.f, -0.3f, 0.f}});
              }),
              AllOf(HasSubstr("delays_ms[1]"), HasSubstr("-0.3"), HasSubstr("source -> target")));
  EXPECT_THAT(message_of<ParameterError>([&] { p.connect(source, other, "ge", OneToOne{1.0f, -2.0}); }),
              AllOf(HasSubstr("delay_ms"), HasSubstr("-2")));
}

TEST_F(ConnectivityErrors, SparseArraysThatDisagree) {
  // row_offsets must have sources + 1 entries.
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Sparse{{0, 1, 2}, {0, 1}, {1.f, 1.f}}); }),
              AllOf(HasSubstr("row_offsets"), HasSubstr("3 entries"), HasSubstr("expected 4")));
  // The last offset, the targets and the weights must agree.
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Sparse{{0, 1, 2, 3}, {0, 1, 2}, {1.f, 1.f}}); }),
              AllOf(HasSubstr("targets has 3"), HasSubstr("weights 2")));
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Sparse{{0, 1, 2, 5}, {0, 1, 2}, {1.f, 1.f, 1.f}}); }),
              AllOf(HasSubstr("ends at 5"), HasSubstr("targets has 3")));
  // Per-synapse delays, one per synapse.
  EXPECT_THAT(message_of<ParameterError>([&] {
                p.connect(source, target, "ge", Sparse{{0, 1, 2, 3}, {0, 1, 2}, {1.f, 1.f, 1.f}, {0.f, 1.f}});
              }),
              AllOf(HasSubstr("delays_ms has 2"), HasSubstr("expected 3")));
  // Offsets must not decrease.
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Sparse{{0, 2, 1, 3}, {0, 1, 2}, {1.f, 1.f, 1.f}}); }),
              AllOf(HasSubstr("row_offsets"), HasSubstr("2 then 1")));
  // Offsets must start at 0: the targets before the first would belong to no source.
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Sparse{{1, 2, 3, 4}, {0, 1, 2, 3}, {1.f, 1.f, 1.f, 1.f}}); }),
              AllOf(HasSubstr("row_offsets starts at 1"), HasSubstr("expected 0"), HasSubstr("source -> target")));
  // Targets must exist.
  EXPECT_THAT(message_of<ParameterError>(
                  [&] { p.connect(source, target, "ge", Sparse{{0, 1, 2, 3}, {0, 9, 2}, {1.f, 1.f, 1.f}}); }),
              AllOf(HasSubstr("targets[1] = 9"), HasSubstr("source 1"), HasSubstr("< 4"),
                    HasSubstr("source -> target")));
  EXPECT_TRUE(p.projections().empty());
}

TEST_F(ConnectivityErrors, UniformPatternsBetweenPopulationsOfDifferentSizes) {
  EXPECT_THAT(message_of<ParameterError>([&] { p.connect(source, target, "ge", OneToOne{1.0f}); }),
              AllOf(HasSubstr("one-to-one"), HasSubstr("3 and 4"), HasSubstr("source -> target")));
  EXPECT_THAT(message_of<ParameterError>([&] { p.connect(target, source, "ge", AllToAllButSelf{1.0f}); }),
              HasSubstr("all-to-all-but-self"));
  EXPECT_NO_THROW(p.connect(source, other, "ge", OneToOne{1.0f}));
}

TEST(ModelErrors, PoissonRates) {
  Partition p;
  auto& input = p.add_population<PoissonSource>("input", 5);
  const std::vector<float> three(3, 10.f);
  EXPECT_THAT(message_of<ParameterError>([&] { input.state().set_rates(three); }),
              AllOf(HasSubstr("got 3"), HasSubstr("expected 5")));
  const std::vector<float> negative{1.f, 2.f, -2.5f, 4.f, 5.f};
  EXPECT_THAT(message_of<ParameterError>([&] { input.state().set_rates(negative); }),
              AllOf(HasSubstr("rate"), HasSubstr("-2.5")));
  EXPECT_THAT(message_of<ParameterError>([&] { input.state().set_all(-5.f); }),
              AllOf(HasSubstr("rate"), HasSubstr("-5")));
  EXPECT_THAT(message_of<ParameterError>([&] { input.state().set_all(INFINITY); }),
              AllOf(HasSubstr("finite"), HasSubstr("inf")));
  EXPECT_EQ(input.read(0, 0), 0.0);  // a refused rate leaves the rates as they were
  auto& drive = p.add_population<RateSource>("drive", 2);
  EXPECT_THAT(message_of<ParameterError>([&] { drive.state().set_all(-5.f); }),
              AllOf(HasSubstr("rate"), HasSubstr("-5")));
  EXPECT_THAT(message_of<ParameterError>([&] { p.add_population<PoissonSource>("bad", 2, {.initial_rate_hz = -1.0}); }),
              AllOf(HasSubstr("initial_rate_hz"), HasSubstr("-1"), HasSubstr("'bad'")));
}

TEST(ModelErrors, SpikeListSource) {
  Partition p;
  EXPECT_THAT(message_of<ParameterError>([&] { p.add_population<SpikeListSource>("early", 2, {{{-1.0, 0}}}); }),
              AllOf(HasSubstr("time_ms"), HasSubstr("-1")));
  EXPECT_THAT(message_of<ParameterError>([&] { p.add_population<SpikeListSource>("small", 2, {{{1.0, 5}}}); }),
              AllOf(HasSubstr("index 5"), HasSubstr("< 2")));
}

TEST(ModelErrors, NormalisationTotal) {
  const std::vector<Synapse> synapses{{0, 0, 1.f, 0}};
  SynapseMatrix m(1, 1, synapses);
  EXPECT_THAT(message_of<ParameterError>([&] { normalise_incoming(m, -78); }),
              AllOf(HasSubstr("total"), HasSubstr("-78")));
  EXPECT_THAT(message_of<ParameterError>([&] { normalise_incoming(m, 0); }),
              AllOf(HasSubstr("total"), HasSubstr("got 0")));
}

}  // namespace
