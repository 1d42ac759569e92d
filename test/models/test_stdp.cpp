// TraceStdp weight changes for hand-built spike pairs against the rule written out by hand:
//   pre arrival at step a:  w += sign nu_pre post1(a),            post1(t) = exp(-(t - p_last) dt / tau_post1)
//   post spike at step p:   w += nu_post post2_before(p) pre(p),  pre(t)   = exp(-(t - a_last) dt / tau_pre)
//                                                                 post2_before(p) = exp(-(p - p_last) dt / tau_post2)
// Traces are set to 1 on their event (never incremented); a trace whose event never happened is 0.
// Within a step the pre-synaptic pathway runs before the post-synaptic one; every change is clipped
// to [w_min, w_max].
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::kDt;

// A neuron that fires at listed steps and accumulates whatever arrives into its "ge" port (no
// decay), so that the delivered weights can be read back. Every neuron of the population fires at
// the same steps.
struct ScriptedNeuron {
  static constexpr std::string_view name = "scripted_neuron";
  static constexpr std::array<std::string_view, 1> ports{"ge"};
  static constexpr std::array<std::string_view, 1> variables{"ge"};

  struct Parameters {
    std::vector<Step> firing_steps;  // increasing
  };
  struct Constants {
    std::vector<Step> firing_steps;
  };
  struct State {
    std::vector<float> ge;
    std::size_t next = 0;
  };

  static Constants derive(const Parameters& p, double) {
    for (std::size_t i = 1; i < p.firing_steps.size(); ++i)
      if (p.firing_steps[i] <= p.firing_steps[i - 1])
        fail_parameter("firing_steps must increase, got {} after {}", p.firing_steps[i], p.firing_steps[i - 1]);
    return {p.firing_steps};
  }
  static State initial_state(const Parameters&, std::size_t n) { return {std::vector<float>(n, 0.f), 0}; }
  static void integrate(State&, const Constants&, const StepContext&) {}
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes) {
    if (s.next < c.firing_steps.size() && c.firing_steps[s.next] == ctx.step) {
      for (Index i = 0; i < s.ge.size(); ++i) spikes.push_back(i);
      ++s.next;
    }
  }
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State& s, std::size_t) { return s.ge.data(); }
  static double read(const State& s, std::size_t, Index i) { return s.ge[i]; }
};
static_assert(NeuronModel<ScriptedNeuron>);

// exp(-steps dt / tau): the value of a trace `steps` after its event.
double decay(Step steps, double tau_ms) { return std::exp(-double(steps) * kDt / tau_ms); }

TraceStdp::Parameters rule_parameters(PreTermSign sign) {
  TraceStdp::Parameters p;  // tau_pre 20, tau_post1 20, tau_post2 40 ms (the reference values)
  p.nu_pre = 0.01;          // larger than the reference so that every change is far above float resolution
  p.nu_post = 0.05;
  p.pre_sign = sign;
  return p;
}

// One pre-synaptic source with emissions at the given steps, one scripted post neuron, one
// plastic synapse of initial weight w0 and delay `delay_ms`; returns the weight after `steps`.
struct PairRun {
  float weight;
  std::vector<double> ge;  // the post neuron's accumulated input after every step
};

PairRun run_pair(const std::vector<Step>& pre_steps, const std::vector<Step>& post_steps, float w0,
                 const TraceStdp::Parameters& rule, Step steps, double delay_ms = 0, bool learning = true) {
  Partition partition({.dt_ms = kDt});
  SpikeListSource::Parameters pre_spikes;
  for (Step s : pre_steps) pre_spikes.spikes.push_back({s * kDt, 0});
  auto& pre = partition.add_population<SpikeListSource>("pre", 1, pre_spikes);
  auto& post = partition.add_population<ScriptedNeuron>("post", 1, {post_steps});
  auto& projection =
      partition.connect(pre, post, "ge", Dense{Eigen::MatrixXf::Constant(1, 1, w0), {}, delay_ms}, TraceStdp{rule});
  auto& ge = partition.monitor_state(post, "ge", {0});
  partition.set_learning(learning);
  partition.run_steps(steps);
  PairRun r{projection.matrix().weights()[0], {}};
  for (std::size_t s = 0; s < ge.steps_recorded(); ++s) r.ge.push_back(ge.at(s, 0));
  return r;
}

constexpr float kWeightTolerance = 1e-6f;  // a few float roundings of a weight near 0.5

class TraceStdpBothSigns : public ::testing::TestWithParam<PreTermSign> {
 protected:
  double sign() const { return double(int(GetParam())); }
  TraceStdp::Parameters rule() const { return rule_parameters(GetParam()); }
};

TEST_P(TraceStdpBothSigns, PreBeforePost) {
  const auto p = rule();
  // post 100 (first post spike: post2_before = 0, no change), pre 150, post 300.
  const PairRun r = run_pair({150}, {100, 300}, 0.5f, p, 400);
  const double expected = 0.5 + sign() * p.nu_pre * decay(150 - 100, p.tau_post1_ms) +
                          p.nu_post * decay(300 - 100, p.tau_post2_ms) * decay(300 - 150, p.tau_pre_ms);
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
}

TEST_P(TraceStdpBothSigns, PostBeforePre) {
  const auto p = rule();
  // post 100, post 200 (no pre trace yet: no change), pre 260.
  const PairRun r = run_pair({260}, {100, 200}, 0.5f, p, 400);
  const double expected = 0.5 + sign() * p.nu_pre * decay(260 - 200, p.tau_post1_ms);
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
}

TEST_P(TraceStdpBothSigns, SeveralPairs) {
  const auto p = rule();
  // Events in order: post 50, pre 80, post 120, pre 200, pre 230, post 260, pre 390, post 400.
  const PairRun r = run_pair({80, 200, 230, 390}, {50, 120, 260, 400}, 0.5f, p, 500);
  const double s = sign();
  double expected = 0.5;
  expected += s * p.nu_pre * decay(80 - 50, p.tau_post1_ms);                                         // pre 80
  expected += p.nu_post * decay(120 - 50, p.tau_post2_ms) * decay(120 - 80, p.tau_pre_ms);          // post 120
  expected += s * p.nu_pre * decay(200 - 120, p.tau_post1_ms);                                      // pre 200
  expected += s * p.nu_pre * decay(230 - 120, p.tau_post1_ms);                                      // pre 230
  expected += p.nu_post * decay(260 - 120, p.tau_post2_ms) * decay(260 - 230, p.tau_pre_ms);        // post 260
  expected += s * p.nu_pre * decay(390 - 260, p.tau_post1_ms);                                      // pre 390
  expected += p.nu_post * decay(400 - 260, p.tau_post2_ms) * decay(400 - 390, p.tau_pre_ms);        // post 400
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
}

TEST_P(TraceStdpBothSigns, SameStepPreAndPostRunsThePrePathwayFirst) {
  const auto p = rule();
  // post 100, then pre and post both at 200. Pre pathway first: its post1 is still the one of
  // step 100, and the post spike then sees a fresh pre trace of 1.
  const PairRun r = run_pair({200}, {100, 200}, 0.5f, p, 300);
  const double expected =
      0.5 + sign() * p.nu_pre * decay(200 - 100, p.tau_post1_ms) + p.nu_post * decay(200 - 100, p.tau_post2_ms) * 1.0;
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
  // The other order would give sign nu_pre * 1 and no post term: clearly different.
  const double post_first = 0.5 + sign() * p.nu_pre * 1.0;
  EXPECT_GT(std::abs(r.weight - post_first), 100 * kWeightTolerance);
}

TEST_P(TraceStdpBothSigns, SameStepPostCountsBeforeTheNextArrival) {
  const auto p = rule();
  // post 100, pre and post at 200, pre 250: the post term of 200 is in the weight that 250
  // delivers and changes (the whole-row path defers it to that arrival), then post 330.
  const PairRun r = run_pair({200, 250}, {100, 200, 330}, 0.5f, p, 400);
  const double s = sign();
  double expected = 0.5;
  expected += s * p.nu_pre * decay(200 - 100, p.tau_post1_ms);                                  // pre 200
  expected += p.nu_post * decay(200 - 100, p.tau_post2_ms) * 1.0;                               // post 200
  const double delivered_at_250 = expected;
  expected += s * p.nu_pre * decay(250 - 200, p.tau_post1_ms);                                  // pre 250
  expected += p.nu_post * decay(330 - 200, p.tau_post2_ms) * decay(330 - 250, p.tau_pre_ms);   // post 330
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
  // The post neuron's ge accumulates what arrives: w0 at 200, then the weight of 250.
  ASSERT_GT(r.ge.size(), 251u);
  EXPECT_NEAR(r.ge[250] - r.ge[249], delivered_at_250, kWeightTolerance);
}

TEST_P(TraceStdpBothSigns, ArrivalIsEmissionPlusDelay) {
  const auto p = rule();
  const double delay_ms = 2.5;  // 25 steps
  const Step emitted = 140, arrival = emitted + 25;
  const PairRun r = run_pair({emitted}, {100, 180}, 0.5f, p, 300, delay_ms);
  const double expected = 0.5 + sign() * p.nu_pre * decay(arrival - 100, p.tau_post1_ms) +
                          p.nu_post * decay(180 - 100, p.tau_post2_ms) * decay(180 - arrival, p.tau_pre_ms);
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
  // The weight is delivered at arrival, before the pre term changes it.
  EXPECT_EQ(r.ge[arrival - 1], 0.0);
  EXPECT_EQ(r.ge[arrival], 0.5f);
}

INSTANTIATE_TEST_SUITE_P(PreTerm, TraceStdpBothSigns,
                         ::testing::Values(PreTermSign::Potentiate, PreTermSign::Depress),
                         [](const auto& info) { return info.param == PreTermSign::Potentiate ? "Potentiate" : "Depress"; });

TEST(TraceStdp, PerSynapseDelaysInOneProjection) {
  // Two sources fire together at step 140 through delays 0 and 2.5 ms into one post neuron that
  // fires at 100 and 180: each synapse sees its own arrival time.
  const auto p = rule_parameters(PreTermSign::Potentiate);
  Partition partition({.dt_ms = kDt});
  auto& pre = partition.add_population<SpikeListSource>("pre", 2, {{{14.0, 0}, {14.0, 1}}});
  auto& post = partition.add_population<ScriptedNeuron>("post", 1, {{100, 180}});
  Eigen::MatrixXf weights = Eigen::MatrixXf::Constant(2, 1, 0.5f);
  Eigen::MatrixXf delays(2, 1);
  delays << 0.0f, 2.5f;
  auto& projection = partition.connect(pre, post, "ge", Dense{weights, delays}, TraceStdp{p});
  partition.set_learning(true);
  partition.run_steps(300);
  const auto& m = projection.matrix();
  for (Index source : {0u, 1u}) {
    const Step arrival = 140 + (source == 0 ? 0 : 25);
    const double expected = 0.5 + p.nu_pre * decay(arrival - 100, p.tau_post1_ms) +
                            p.nu_post * decay(180 - 100, p.tau_post2_ms) * decay(180 - arrival, p.tau_pre_ms);
    EXPECT_NEAR(m.weights()[m.row_begin(source)], expected, kWeightTolerance) << "source " << source;
  }
}

TEST(TraceStdp, ClipsAtWMax) {
  auto p = rule_parameters(PreTermSign::Potentiate);
  p.nu_post = 0.5;
  p.w_max = 0.9;
  // pre 105 takes 0.85 -> 0.85 + 0.01 e^{-5 dt/20} ~ 0.86; post 110 adds ~0.48: clipped to 0.9.
  const PairRun r = run_pair({105}, {100, 110}, 0.85f, p, 200);
  const double unclipped = 0.85 + p.nu_pre * decay(5, p.tau_post1_ms) +
                           p.nu_post * decay(10, p.tau_post2_ms) * decay(5, p.tau_pre_ms);
  ASSERT_GT(unclipped, p.w_max);
  EXPECT_EQ(r.weight, float(p.w_max));
}

TEST(TraceStdp, ClipsAtWMin) {
  auto p = rule_parameters(PreTermSign::Depress);
  p.w_min = 0.1;
  // Depression of nu_pre e^{-dt/20} ~ 0.00995 from 0.105: clipped to 0.1.
  const PairRun r = run_pair({101}, {100}, 0.105f, p, 200);
  ASSERT_LT(0.105 - p.nu_pre * decay(1, p.tau_post1_ms), p.w_min);
  EXPECT_EQ(r.weight, float(p.w_min));
}

TEST(TraceStdp, NoChangeWithoutLearningButTheWeightIsStillDelivered) {
  const auto p = rule_parameters(PreTermSign::Potentiate);
  const PairRun r = run_pair({150, 250}, {100, 200, 300}, 0.5f, p, 400, 0, /*learning=*/false);
  EXPECT_EQ(r.weight, 0.5f);
  EXPECT_EQ(r.ge.back(), 1.0f);  // two deliveries of 0.5
}

TEST(TraceStdp, TracesAreSetNotIncremented) {
  // Two pre spikes close together then a post spike: the post term uses pre = exp(-dt_last / tau),
  // not the sum of both spikes' traces.
  const auto p = rule_parameters(PreTermSign::Potentiate);
  const PairRun r = run_pair({140, 150}, {100, 160}, 0.5f, p, 300);
  const double expected = 0.5 + p.nu_pre * decay(140 - 100, p.tau_post1_ms) + p.nu_pre * decay(150 - 100, p.tau_post1_ms) +
                          p.nu_post * decay(160 - 100, p.tau_post2_ms) * decay(160 - 150, p.tau_pre_ms);
  EXPECT_NEAR(r.weight, expected, kWeightTolerance);
}

TEST(TraceStdp, TraceAccessorsReadTheDecayedTraces) {
  const auto p = rule_parameters(PreTermSign::Potentiate);
  Partition partition({.dt_ms = kDt});
  auto& pre = partition.add_population<SpikeListSource>("pre", 1, {{{5.0, 0}}});
  auto& post = partition.add_population<ScriptedNeuron>("post", 1, {{30}});
  auto& projection = partition.connect(pre, post, "ge", Dense{Eigen::MatrixXf::Constant(1, 1, 0.5f)}, TraceStdp{p});
  partition.set_learning(true);
  partition.run_steps(100);
  EXPECT_DOUBLE_EQ(projection.rule().pre_trace(projection.matrix(), 0, 100), decay(100 - 50, p.tau_pre_ms));
  EXPECT_DOUBLE_EQ(projection.rule().post1_trace(0, 100), decay(100 - 30, p.tau_post1_ms));
  EXPECT_DOUBLE_EQ(projection.rule().post2_trace(0, 100), decay(100 - 30, p.tau_post2_ms));
}

}  // namespace
