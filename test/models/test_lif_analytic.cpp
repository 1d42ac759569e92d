// The LIF models against closed-form solutions.
//
// Current step from rest, tau dv/dt = (E - v) + R I, v(0) = E:
//   continuous                  v(t)   = E + R I (1 - exp(-t / tau))
//   exponential integrator      v_n    = E + R I (1 - f^n),        f = exp(-dt / tau)   (exact)
//   forward Euler               v_n    = E + R I (1 - (1 - a)^n),  a = dt / tau
// Conductances after one input of weight w: g_n = w d^n with d the per-step decay factor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::kDt;
constexpr double kFloatEps = std::numeric_limits<float>::epsilon();  // 2^-23: one ulp at 1

double ulp_of(double magnitude) { return std::nextafter(float(magnitude), INFINITY) - float(magnitude); }

// A current step onto one LifCurr neuron at rest; the voltage after every step.
struct CurrentStep {
  double e_rest = -65, r_m = 10, i_na = 2, tau_m = 10;
  double v_thresh = 1e9;  // no spike unless a test asks for one
  double refractory_ms = 2;
  Integration membrane = Integration::Exponential;

  double drive() const { return r_m * i_na; }  // R I, mV

  LifCurr::Parameters parameters() const {
    LifCurr::Parameters p;
    p.e_rest_mv = e_rest;
    p.v_reset_mv = e_rest;
    p.v_init_mv = e_rest;
    p.v_thresh_mv = v_thresh;
    p.tau_m_ms = tau_m;
    p.r_m_mohm = r_m;
    p.i_offset_na = i_na;
    p.refractory_ms = refractory_ms;
    p.membrane = membrane;
    return p;
  }
};

struct Recording {
  std::vector<double> v;
  std::vector<Step> spike_steps;
};

Recording run_current_step(const CurrentStep& setup, Step steps) {
  Partition partition({.dt_ms = kDt});
  auto& neuron = partition.add_population<LifCurr>("neuron", 1, setup.parameters());
  auto& trace = partition.monitor_state(neuron, "v", {0});
  auto& raster = partition.monitor_spikes(neuron);
  partition.run_steps(steps);
  Recording r;
  for (std::size_t s = 0; s < trace.steps_recorded(); ++s) r.v.push_back(trace.at(s, 0));
  for (const SpikeEvent& e : raster.events()) r.spike_steps.push_back(e.step);
  return r;
}

// Rounding bound of the float recursion v <- v_inf + (v - v_inf) f over any number of steps.
// Each step rounds twice (the product and the sum), at most one ulp of |v| together; an error is
// multiplied by f on every later step, so errors sum to at most ulp / (1 - f). Rounding f to float
// (relative 2^-24) changes f^n by n 2^-24 f^n <= 2^-24 / (e (1 - f)) relative; rounding v_inf
// costs half an ulp that never decays.
double float_recursion_bound(double v_max, double drive, double f) {
  const double per_step = ulp_of(v_max);
  return per_step / (1.0 - f) + drive * 0.5 * kFloatEps / (std::exp(1.0) * (1.0 - f)) + per_step;
}

TEST(LifCurrAnalytic, ExponentialIntegratorMatchesTheContinuousSolutionAtEveryStep) {
  const CurrentStep setup;
  const Step steps = 1000;  // 10 membrane time constants
  const Recording r = run_current_step(setup, steps);
  ASSERT_EQ(r.v.size(), std::size_t(steps));
  ASSERT_TRUE(r.spike_steps.empty());
  const double f = std::exp(-kDt / setup.tau_m);
  const double tolerance = float_recursion_bound(std::abs(setup.e_rest), setup.drive(), f);
  double worst = 0;
  for (Step s = 0; s < steps; ++s) {
    const double t = (s + 1) * kDt;  // the sample after step s holds v((s + 1) dt)
    const double expected = setup.e_rest + setup.drive() * (1.0 - std::exp(-t / setup.tau_m));
    ASSERT_NEAR(r.v[s], expected, tolerance) << "step " << s;
    worst = std::max(worst, std::abs(r.v[s] - expected));
  }
  // Not trivially satisfied: the voltage really travels most of the way to E + R I.
  EXPECT_GT(r.v.back() - setup.e_rest, 0.99 * setup.drive());
  RecordProperty("max_abs_error_mv", std::to_string(worst));
}

TEST(LifCurrAnalytic, EulerMatchesItsDiscreteClosedFormAndTheContinuousSolutionWithinItsBound) {
  CurrentStep setup;
  setup.membrane = Integration::Euler;
  const Step steps = 1000;
  const Recording r = run_current_step(setup, steps);
  const double a = kDt / setup.tau_m;
  const double float_tol = float_recursion_bound(std::abs(setup.e_rest), setup.drive(), 1.0 - a);
  // Global error of Euler for this linear equation: with x = n a,
  //   0 <= exp(-x) - (1 - a)^n <= n (exp(-a) - (1 - a)) exp(-(n - 1) a) <= n (a^2 / 2) exp(a - x)
  // and n a exp(-x) = x exp(-x) <= 1 / e, so |v_n - v(n dt)| <= R I (a / 2) exp(a - 1) = O(dt / tau).
  const double euler_bound = setup.drive() * 0.5 * a * std::exp(a - 1.0);
  double worst_vs_continuous = 0;
  for (Step s = 0; s < steps; ++s) {
    const double n = double(s + 1);
    const double discrete = setup.e_rest + setup.drive() * (1.0 - std::pow(1.0 - a, n));
    const double continuous = setup.e_rest + setup.drive() * (1.0 - std::exp(-n * a));
    ASSERT_NEAR(r.v[s], discrete, float_tol) << "step " << s;
    ASSERT_NEAR(r.v[s], continuous, euler_bound + float_tol) << "step " << s;
    // Euler approaches v_inf faster than the exact solution: never below it.
    ASSERT_GE(r.v[s], continuous - float_tol) << "step " << s;
    worst_vs_continuous = std::max(worst_vs_continuous, std::abs(r.v[s] - continuous));
  }
  // The bound is tight (its leading term R I a / (2 e) is reached near t = tau): this is Euler.
  EXPECT_GT(worst_vs_continuous, 0.95 * setup.drive() * 0.5 * a / std::exp(1.0));
  RecordProperty("max_euler_error_mv", std::to_string(worst_vs_continuous));
}

TEST(LifCurrAnalytic, FirstSpikeAtThePredictedStep) {
  CurrentStep setup;
  setup.v_thresh = -50;  // (thr - E) / (R I) = 0.75
  const double x = (setup.v_thresh - setup.e_rest) / setup.drive();
  const double t_star = -setup.tau_m * std::log(1.0 - x);  // 13.86 ms

  // Exponential integrator: v after step k is v((k + 1) dt), so the first step whose sample exceeds
  // the threshold is the one with k dt < t* <= (k + 1) dt.
  {
    const Recording r = run_current_step(setup, 400);
    ASSERT_FALSE(r.spike_steps.empty());
    const Step predicted = Step(std::floor(t_star / kDt));
    EXPECT_EQ(r.spike_steps.front(), predicted);
    EXPECT_LT(r.spike_steps.front() * kDt, t_star);
    EXPECT_GE((r.spike_steps.front() + 1) * kDt, t_star);
  }
  // Euler: the n-th update exceeds the threshold once (1 - a)^n < 1 - x.
  {
    setup.membrane = Integration::Euler;
    const double a = kDt / setup.tau_m;
    const Recording r = run_current_step(setup, 400);
    ASSERT_FALSE(r.spike_steps.empty());
    const Step predicted = Step(std::floor(std::log(1.0 - x) / std::log(1.0 - a)));
    EXPECT_EQ(r.spike_steps.front(), predicted);
    // Euler crosses early: n_E = ln(1 - x) / ln(1 - a) >= (t* / dt)(1 - a / 2 - a^2), within a step.
    const double spike_ms = r.spike_steps.front() * kDt;
    EXPECT_LE(spike_ms, t_star);
    EXPECT_GE(spike_ms, t_star * (1.0 - 0.5 * a - a * a) - kDt);
  }
}

// After a spike at step k the voltage is held at v_reset for refractory_ms: the samples of steps
// k .. k + R - 1 (R = refractory_ms / dt) equal v_reset and integration resumes at step k + R.
// With a constant current the neuron then fires with the period R - 1 + n_reset, where n_reset
// is the number of updates from v_reset to above threshold.
TEST(LifCurrAnalytic, RefractoryHoldLengthAndFiringPeriod) {
  for (double refractory_ms : {2.0, 5.0}) {
    CurrentStep setup;
    setup.v_thresh = -50;
    setup.refractory_ms = refractory_ms;
    const Step hold = Step(std::llround(refractory_ms / kDt));
    const Recording r = run_current_step(setup, 2000);
    const double f = std::exp(-kDt / setup.tau_m);
    const double v_inf = setup.e_rest + setup.drive();
    const Step n_reset = Step(std::floor(std::log((v_inf - setup.v_thresh) / (v_inf - setup.e_rest)) / std::log(f))) + 1;
    const Step first = n_reset - 1;  // from rest (v_init = v_reset): no hold before the first spike
    const Step period = hold - 1 + n_reset;
    ASSERT_GE(r.spike_steps.size(), 5u) << "refractory " << refractory_ms;
    for (std::size_t i = 0; i < r.spike_steps.size(); ++i)
      EXPECT_EQ(r.spike_steps[i], first + Step(i) * period) << "spike " << i << ", refractory " << refractory_ms;
    for (Step k : r.spike_steps) {
      if (k + hold >= Step(r.v.size())) break;
      for (Step s = k; s < k + hold; ++s) ASSERT_EQ(r.v[s], float(setup.e_rest)) << "held sample " << s;
      EXPECT_GT(r.v[k + hold], float(setup.e_rest)) << "integration resumes at step " << k + hold;
    }
  }
}

// One input spike of weight w into a port of a conductance neuron, monitored after every step.
template <class Model>
std::vector<double> conductance_after_one_spike(const char* port, float w, Integration method, Step spike_step,
                                                Step steps, typename Model::Parameters p = {}) {
  p.conductances = method;
  Partition partition({.dt_ms = kDt});
  auto& source = partition.add_population<SpikeListSource>("source", 1, {{{spike_step * kDt, 0}}});
  auto& neuron = partition.add_population<Model>("neuron", 1, p);
  partition.connect(source, neuron, port, OneToOne{w});
  auto& trace = partition.monitor_state(neuron, port, {0});
  partition.run_steps(steps);
  std::vector<double> g;
  for (std::size_t s = 0; s < trace.steps_recorded(); ++s) g.push_back(trace.at(s, 0));
  return g;
}

template <class Model>
class ConductanceDecay : public ::testing::Test {};
using ConductanceModels = ::testing::Types<LifCond, LifCondAdaptive>;
TYPED_TEST_SUITE(ConductanceDecay, ConductanceModels);

TYPED_TEST(ConductanceDecay, SingleInputDecaysByTheStepFactor) {
  using Model = TypeParam;
  const typename Model::Parameters defaults;
  struct Case {
    const char* port;
    double tau_ms;
  };
  const Case cases[] = {{"ge", defaults.tau_ge_ms}, {"gi", defaults.tau_gi_ms}};
  const float w = 0.75f;
  const Step spike_step = 10, steps = 150;
  for (const Case& c : cases) {
    for (Integration method : {Integration::Euler, Integration::Exponential}) {
      const double factor = method == Integration::Euler ? 1.0 - kDt / c.tau_ms : std::exp(-kDt / c.tau_ms);
      const float factor_f = float(factor);
      const auto g = conductance_after_one_spike<Model>(c.port, w, method, spike_step, steps);
      for (Step s = 0; s < spike_step; ++s) ASSERT_EQ(g[s], 0.0) << c.port << " before the input, step " << s;
      ASSERT_EQ(g[spike_step], w) << c.port << ": the input lands at its step, undecayed";
      for (Step s = spike_step + 1; s < steps; ++s) {
        const int n = int(s - spike_step);
        // Exactly one float multiplication by the factor per step ...
        ASSERT_EQ(float(g[s]), float(g[s - 1]) * factor_f) << c.port << " step " << s;
        // ... which is w d^n up to the float rounding of d and of each product.
        const double expected = w * std::pow(factor, n);
        const double relative = (n + 1) * kFloatEps;
        ASSERT_NEAR(g[s], expected, relative * expected) << c.port << " step " << s;
      }
      EXPECT_LT(g.back(), 1e-3 * w) << c.port << ": the conductance has decayed";
    }
  }
}

// The membrane of a conductance LIF under one conductance pulse against an independent
// double-precision forward-Euler loop of the same equations and the same step order:
// integrate (v from the conductances of the previous step, then decay), then input arrives.
template <class Model>
void expect_membrane_matches_double_loop(typename Model::Parameters p, float w_e, float w_i, Step spike_step,
                                         Step steps, double tolerance_mv) {
  Partition partition({.dt_ms = kDt});
  auto& source = partition.add_population<SpikeListSource>("source", 1, {{{spike_step * kDt, 0}}});
  auto& neuron = partition.add_population<Model>("neuron", 1, p);
  partition.connect(source, neuron, "ge", OneToOne{w_e});
  partition.connect(source, neuron, "gi", OneToOne{w_i});
  auto& trace = partition.monitor_state(neuron, "v", {0});
  auto& raster = partition.monitor_spikes(neuron);
  partition.run_steps(steps);
  ASSERT_TRUE(raster.events().empty());

  double v = p.v_init_mv, ge = 0, gi = 0, peak_change = 0;
  for (Step s = 0; s < steps; ++s) {
    const double dv = ((p.e_rest_mv - v) + ge * (p.e_exc_mv - v) + gi * (p.e_inh_mv - v)) * kDt / p.tau_m_ms;
    v += dv;
    ge *= 1.0 - kDt / p.tau_ge_ms;
    gi *= 1.0 - kDt / p.tau_gi_ms;
    if (s == spike_step) ge += w_e, gi += w_i;
    ASSERT_NEAR(trace.at(s, 0), v, tolerance_mv) << "step " << s;
    peak_change = std::max(peak_change, std::abs(v - p.v_init_mv));
  }
  EXPECT_GT(peak_change, 1.0) << "the pulse must move the membrane for the comparison to mean something";
}

TEST(ConductanceMembrane, LifCondResponseToOnePulseMatchesDoubleEuler) {
  LifCond::Parameters p;
  p.v_init_mv = p.e_rest_mv;  // start at rest: the whole response is the pulse's
  expect_membrane_matches_double_loop<LifCond>(p, 2.0f, 0.0f, 20, 600, 2e-4);
  // Excitation and inhibition together: the membrane first hyperpolarises (tau_gi < tau_ge).
  expect_membrane_matches_double_loop<LifCond>(p, 2.0f, 3.0f, 20, 600, 2e-4);
}

TEST(ConductanceMembrane, LifCondAdaptiveResponseToOnePulseMatchesDoubleEuler) {
  // Default start at v_init = -105 mV, relaxing towards E_rest = -65 mV with tau_m = 100 ms while
  // the pulse arrives; threshold theta - offset + v_thresh = -52 mV is never reached.
  LifCondAdaptive::Parameters p;
  expect_membrane_matches_double_loop<LifCondAdaptive>(p, 5.0f, 1.0f, 50, 3000, 2e-3);
}

}  // namespace
