// The expected drive of rate-coded input: per step it delivers exactly sum(weight * rate * dt),
// it equals the mean of what the Poisson spike trains of the same rates deliver, it follows rate
// changes, and it refuses a source that is not a rate source or weights of the wrong shape.
#include <gtest/gtest.h>

#include <string>

#include "../support/time_step.hpp"
#include "../support/input_probe.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::InputProbe;

using neuroshard::test_support::kDt;

Eigen::MatrixXf two_by_three() {
  Eigen::MatrixXf w(2, 3);
  w << 0.5f, 1.0f, 0.0f,  //
      0.25f, 2.0f, 3.0f;
  return w;
}

std::vector<double> delivered_each_step(Partition& p, const PopulationBase& probe, Step steps) {
  std::vector<double> values;
  for (Step s = 0; s < steps; ++s) {
    p.step();
    values.push_back(probe.read(0, 2));
  }
  return values;
}

TEST(ExpectedDrive, DeliversWeightTimesRateTimesDtEveryStep) {
  Partition p({.dt_ms = kDt});
  auto& rates = p.add_population<RateSource>("rates", 2);
  auto& probe = p.add_population<InputProbe>("probe", 3);
  p.connect(rates, probe, "in", ExpectedDrive{two_by_three()});
  const std::vector<float> hz{20.f, 40.f};
  rates.state().set_rates(hz);
  p.step();
  // Worked by hand, dt = 1e-4 s: target 0: 0.5*20 + 0.25*40 = 20 -> 2e-3; target 1: 1*20 + 2*40
  // = 100 -> 1e-2; target 2: 3*40 = 120 -> 1.2e-2.
  EXPECT_FLOAT_EQ(probe.read(0, 0), 2e-3f);
  EXPECT_FLOAT_EQ(probe.read(0, 1), 1e-2f);
  EXPECT_FLOAT_EQ(probe.read(0, 2), 1.2e-2f);
  for (double v : delivered_each_step(p, probe, 50)) EXPECT_FLOAT_EQ(v, 1.2e-2f);
  EXPECT_EQ(p.synaptic_events(), 0u);  // no input spike is simulated
}

TEST(ExpectedDrive, FollowsRateChangesAndIsSilentWithoutRates) {
  Partition p({.dt_ms = kDt});
  auto& rates = p.add_population<RateSource>("rates", 2);
  auto& probe = p.add_population<InputProbe>("probe", 3);
  p.connect(rates, probe, "in", ExpectedDrive{two_by_three()});
  for (double v : delivered_each_step(p, probe, 5)) EXPECT_EQ(v, 0.0);
  rates.state().set_all(10.f);
  for (double v : delivered_each_step(p, probe, 5)) EXPECT_FLOAT_EQ(v, 3e-3f);  // 3 * 10 Hz * 1e-4 s
  const std::vector<float> hz{0.f, 5.f};
  rates.state().set_rates(hz);
  for (double v : delivered_each_step(p, probe, 5)) EXPECT_FLOAT_EQ(v, 1.5e-3f);
  rates.state().set_all(0.f);
  for (double v : delivered_each_step(p, probe, 5)) EXPECT_EQ(v, 0.0);
}

TEST(ExpectedDrive, IsTheMeanOfWhatPoissonSpikesOfTheSameRatesDeliver) {
  // 50 sources at 30 Hz with weights 0.1..5: the spiking projection's per-step input averages to
  // the expected drive. Over 200,000 steps (20 s) each source fires ~600 times; the relative
  // standard error of the mean is ~1.6 %, so 6 % is a four-sigma bound.
  constexpr std::size_t kSources = 50;
  Eigen::MatrixXf w(kSources, 3);
  for (Eigen::Index i = 0; i < w.rows(); ++i) w.row(i).setConstant(0.1f * static_cast<float>(i + 1));
  const std::vector<float> hz(kSources, 30.f);

  Partition spiking({.dt_ms = kDt, .seed = 7});
  auto& poisson = spiking.add_population<PoissonSource>("poisson", kSources);
  auto& spiking_probe = spiking.add_population<InputProbe>("probe", 3);
  spiking.connect(poisson, spiking_probe, "in", Dense{w});
  poisson.state().set_rates(hz);

  Partition mean({.dt_ms = kDt});
  auto& rates = mean.add_population<RateSource>("rates", kSources);
  auto& mean_probe = mean.add_population<InputProbe>("probe", 3);
  mean.connect(rates, mean_probe, "in", ExpectedDrive{w});
  rates.state().set_rates(hz);

  constexpr Step kSteps = 200000;
  double sum = 0;
  for (Step s = 0; s < kSteps; ++s) {
    spiking.step();
    sum += spiking_probe.read(0, 0);
  }
  mean.step();
  const double expected = mean_probe.read(0, 0);
  EXPECT_NEAR(expected, 30.0 * 1e-4 * 0.1 * (kSources * (kSources + 1) / 2), 1e-6);  // 0.3825 per step
  EXPECT_NEAR(sum / kSteps, expected, 0.06 * expected);
}

TEST(ExpectedDrive, RefusesOtherSourcesWrongShapesAndNegativeRates) {
  Partition p({.dt_ms = kDt});
  auto& poisson = p.add_population<PoissonSource>("poisson", 2);
  auto& rates = p.add_population<RateSource>("rates", 2);
  auto& probe = p.add_population<InputProbe>("probe", 3);
  try {
    p.connect(poisson, probe, "in", ExpectedDrive{two_by_three()});
    FAIL() << "a Poisson source was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("must be a rate_source population, got poisson_source"), std::string::npos)
        << e.what();
  }
  try {
    p.connect(rates, probe, "in", ExpectedDrive{Eigen::MatrixXf::Ones(3, 2)});
    FAIL() << "3x2 weights were accepted for 2 sources and 3 targets";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("weights are 3x2, expected 2x3"), std::string::npos) << e.what();
  }
  const std::vector<float> negative{1.f, -2.f};
  EXPECT_THROW(rates.state().set_rates(negative), ParameterError);
  const std::vector<float> too_many{1.f, 2.f, 3.f};
  EXPECT_THROW(rates.state().set_rates(too_many), ParameterError);
  EXPECT_THROW(rates.state().set_all(-1.f), ParameterError);
}

}  // namespace
