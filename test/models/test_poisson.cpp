// PoissonSource against the law it promises: on every step each source fires with probability
// p = rate * dt, independently. Counts over N steps are Binomial(N, p); inter-spike intervals (in
// steps) are 1 + Geometric(p): mean 1 / p, variance (1 - p) / p^2, P(ISI > k) = (1 - p)^k.
// Bounds are 5 standard deviations; the seeds are fixed, so the outcome is reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

using neuroshard::test_support::kDt;
constexpr double kSigmas = 5.0;

double step_probability(double rate_hz) { return rate_hz * kDt * 1e-3; }

struct Recorded {
  std::vector<std::vector<Step>> spikes;  // per source, in step order
};

Recorded split_by_source(const SpikeRasterMonitor& raster, std::size_t sources) {
  Recorded r{std::vector<std::vector<Step>>(sources)};
  for (const SpikeEvent& e : raster.events()) r.spikes[e.neuron].push_back(e.step);
  return r;
}

// Sources in groups of `per_rate`, one group per rate, run for `steps`.
class PoissonStatistics : public ::testing::Test {
 protected:
  static constexpr std::size_t kPerRate = 50;
  static constexpr Step kSteps = 2'000'000;  // 200 s
  static inline const std::vector<double> kRates{0.0, 5.0, 20.0, 63.75};

  static void SetUpTestSuite() {
    Partition partition({.dt_ms = kDt, .seed = 2024, .key = 1});
    auto& input = partition.add_population<PoissonSource>("input", kRates.size() * kPerRate);
    std::vector<float> rates;
    for (double r : kRates) rates.insert(rates.end(), kPerRate, float(r));
    input.state().set_rates(rates);
    auto& raster = partition.monitor_spikes(input);
    partition.run_steps(kSteps);
    recorded_ = new Recorded(split_by_source(raster, input.size()));
  }
  static void TearDownTestSuite() { delete recorded_; }

  static const std::vector<Step>& spikes(std::size_t group, std::size_t i) {
    return recorded_->spikes[group * kPerRate + i];
  }
  static inline Recorded* recorded_ = nullptr;
};

TEST_F(PoissonStatistics, CountsPerSourceAreWithinBinomialBounds) {
  for (std::size_t g = 0; g < kRates.size(); ++g) {
    const double p = step_probability(kRates[g]);
    const double mean = kSteps * p, sd = std::sqrt(kSteps * p * (1 - p));
    double total = 0;
    for (std::size_t i = 0; i < kPerRate; ++i) {
      const double count = double(spikes(g, i).size());
      EXPECT_NEAR(count, mean, kSigmas * sd + 1e-12) << kRates[g] << " Hz, source " << i;
      total += count;
    }
    // The mean over the group is tighter by sqrt(kPerRate).
    EXPECT_NEAR(total / kPerRate, mean, kSigmas * sd / std::sqrt(double(kPerRate)) + 1e-12) << kRates[g] << " Hz";
    if (kRates[g] == 0.0) {
      EXPECT_EQ(total, 0.0);
    }
  }
}

TEST_F(PoissonStatistics, InterSpikeIntervalsAreGeometric) {
  for (std::size_t g = 1; g < kRates.size(); ++g) {
    const double p = step_probability(kRates[g]);
    std::vector<double> isi;
    for (std::size_t i = 0; i < kPerRate; ++i) {
      const auto& s = spikes(g, i);
      for (std::size_t k = 1; k < s.size(); ++k) isi.push_back(double(s[k] - s[k - 1]));
    }
    const double n = double(isi.size());
    ASSERT_GT(n, 1000) << kRates[g] << " Hz";
    double sum = 0;
    for (double x : isi) sum += x;
    const double mean = sum / n;
    double squares = 0, beyond_mean = 0, adjacent = 0;
    for (double x : isi) {
      squares += (x - mean) * (x - mean);
      beyond_mean += x > std::round(1 / p);
      adjacent += x == 1;
    }
    const double variance = squares / (n - 1);

    const double expected_mean = 1 / p, expected_variance = (1 - p) / (p * p);
    const double kurtosis = 9 + p * p / (1 - p);  // of the geometric law
    EXPECT_NEAR(mean, expected_mean, kSigmas * std::sqrt(expected_variance / n)) << kRates[g] << " Hz";
    EXPECT_NEAR(variance, expected_variance, kSigmas * expected_variance * std::sqrt((kurtosis - 1) / n))
        << kRates[g] << " Hz";
    // Two points of the distribution: P(ISI > round(1/p)) = (1 - p)^round(1/p) ~ 1/e, P(ISI = 1) = p.
    const double q = std::pow(1 - p, std::round(1 / p));
    EXPECT_NEAR(beyond_mean / n, q, kSigmas * std::sqrt(q * (1 - q) / n)) << kRates[g] << " Hz";
    EXPECT_NEAR(adjacent / n, p, kSigmas * std::sqrt(p * (1 - p) / n) + 1.0 / n) << kRates[g] << " Hz";
  }
}

TEST_F(PoissonStatistics, SourcesAreIndependent) {
  // Counts in 10 ms bins of two independent sources have correlation ~ N(0, 1 / bins).
  const std::size_t g = 3;  // 63.75 Hz
  const Step bin = 100;
  const std::size_t bins = std::size_t(kSteps / bin);
  std::vector<std::vector<double>> binned(kPerRate, std::vector<double>(bins, 0.0));
  for (std::size_t i = 0; i < kPerRate; ++i)
    for (Step s : spikes(g, i)) binned[i][std::size_t(s / bin)] += 1;
  std::vector<double> mean(kPerRate, 0), sd(kPerRate, 0);
  for (std::size_t i = 0; i < kPerRate; ++i) {
    for (double c : binned[i]) mean[i] += c;
    mean[i] /= double(bins);
    for (double c : binned[i]) sd[i] += (c - mean[i]) * (c - mean[i]);
    sd[i] = std::sqrt(sd[i] / double(bins));
  }
  double sum_r = 0;
  for (std::size_t a = 0; a < kPerRate; ++a)
    for (std::size_t b = a + 1; b < kPerRate; ++b) {
      double cov = 0;
      for (std::size_t k = 0; k < bins; ++k) cov += (binned[a][k] - mean[a]) * (binned[b][k] - mean[b]);
      const double r = cov / double(bins) / (sd[a] * sd[b]);
      EXPECT_LT(std::abs(r), kSigmas / std::sqrt(double(bins))) << "sources " << a << " and " << b;
      sum_r += r;
    }
  const double pairs = kPerRate * (kPerRate - 1) / 2.0;
  // The average pair correlation would reveal a shared component (for example a common stream).
  EXPECT_LT(std::abs(sum_r / pairs), 0.01);

  // Same-step coincidences of two sources: N p^2 expected per pair if independent.
  const double p = step_probability(kRates[g]);
  double coincidences = 0;
  for (std::size_t a = 0; a < kPerRate; a += 2) {
    const auto &x = spikes(g, a), &y = spikes(g, a + 1);
    std::size_t i = 0, j = 0;
    while (i < x.size() && j < y.size()) {
      if (x[i] == y[j]) ++coincidences, ++i, ++j;
      else if (x[i] < y[j]) ++i;
      else ++j;
    }
  }
  const double expected = (kPerRate / 2) * kSteps * p * p;
  EXPECT_NEAR(coincidences, expected, kSigmas * std::sqrt(expected));
}

TEST(PoissonSource, RateChangesTakeEffectAtTheNextStep) {
  Partition partition({.dt_ms = kDt, .seed = 5});
  auto& input = partition.add_population<PoissonSource>("input", 100, {.initial_rate_hz = 20.0});
  auto& raster = partition.monitor_spikes(input);
  const Step phase = 200'000;  // 20 s
  partition.run_steps(phase);
  input.state().set_all(0.f);
  partition.run_steps(phase);
  std::vector<float> rates(100, 63.75f);
  for (std::size_t i = 50; i < 100; ++i) rates[i] = 5.f;
  input.state().set_rates(rates);
  partition.run_steps(phase);

  double counts[3][2] = {};
  for (const SpikeEvent& e : raster.events()) counts[e.step / phase][e.neuron >= 50] += 1;
  const auto expect_count = [&](double observed, double rate_hz, const char* what) {
    const double p = step_probability(rate_hz), mean = 50.0 * phase * p;
    EXPECT_NEAR(observed, mean, kSigmas * std::sqrt(mean * (1 - p)) + 1e-12) << what;
  };
  expect_count(counts[0][0], 20.0, "first phase, first half");
  expect_count(counts[0][1], 20.0, "first phase, second half");
  EXPECT_EQ(counts[1][0] + counts[1][1], 0.0) << "no spike after the rates are set to 0";
  expect_count(counts[2][0], 63.75, "third phase at 63.75 Hz");
  expect_count(counts[2][1], 5.0, "third phase at 5 Hz");
}

std::vector<SpikeEvent> poisson_raster(std::uint64_t seed, std::uint64_t key) {
  Partition partition({.dt_ms = kDt, .seed = seed, .key = key});
  auto& input = partition.add_population<PoissonSource>("input", 40, {.initial_rate_hz = 40.0});
  auto& raster = partition.monitor_spikes(input);
  partition.run_steps(20'000);
  return raster.events();
}

TEST(PoissonSource, SameSeedAndKeyGiveTheSameSpikes) {
  const auto a = poisson_raster(11, 3), b = poisson_raster(11, 3);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

TEST(PoissonSource, DifferentKeysOrSeedsGiveDifferentSpikes) {
  const auto base = poisson_raster(11, 3);
  for (auto [seed, key] : {std::pair<std::uint64_t, std::uint64_t>{11, 4}, {11, 0}, {12, 3}}) {
    const auto other = poisson_raster(seed, key);
    ASSERT_GT(other.size(), 1000u);
    EXPECT_NE(other, base) << "seed " << seed << ", key " << key;
    // Not a shifted copy either: most spikes are at different (step, source).
    std::map<std::pair<Step, Index>, int> seen;
    for (const SpikeEvent& e : base) ++seen[{e.step, e.neuron}];
    std::size_t shared = 0;
    for (const SpikeEvent& e : other) shared += seen.count({e.step, e.neuron});
    EXPECT_LT(double(shared), 0.05 * double(other.size())) << "seed " << seed << ", key " << key;
  }
}

}  // namespace
