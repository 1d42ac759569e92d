// The mapping and the quantisation measured separately on a full-size expert (784 -> 400 -> 400)
// shown real Nordland images: excitatory spike counts of the float conductance model, the float
// current model and the integer model, driven by the same input spikes. Until trained experts
// exist, the expert's weights are synthetic: each neuron's weights follow one of the 25 images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "neuroshard/hw/compile.hpp"
#include "neuroshard/hw/fidelity.hpp"
#include "neuroshard/hw/quantiser.hpp"

#include "../support/hw_expert_shape.hpp"
#include "../support/hw_forms.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

// Grey 28 x 28 pixels of Nordland summer images 5000, 5010, ...
std::vector<std::vector<float>> nordland_pixels(std::size_t count) {
  std::vector<std::vector<float>> images;
  for (std::size_t k = 0; k < count; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/nordland/summer/images-%05zu.png", 5000 + 10 * k);
    cv::Mat image = cv::imread(std::string(NEUROSHARD_SHARED_DATA) + name, cv::IMREAD_GRAYSCALE);
    if (image.empty()) return {};
    cv::resize(image, image, {28, 28}, 0, 0, cv::INTER_LINEAR);
    images.emplace_back(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
  }
  return images;
}

struct Measured {
  FidelityReport fidelity;
  QuantisationReport quantisation;
};

Measured measure(const std::string& profile_name, std::size_t queries) {
  const auto pixels = nordland_pixels(25);
  if (pixels.empty()) return {};
  std::vector<std::vector<float>> prototypes, rates;
  for (const auto& p : pixels) {
    prototypes.emplace_back();
    for (float v : p) prototypes.back().push_back(v / 255.f);
  }
  for (std::size_t k = 0; k < queries; ++k) {
    rates.emplace_back();
    for (float v : pixels[k]) rates.back().push_back(v / 4.f);  // rate = pixel / 4 Hz
  }
  double mean_rate = 0;  // the mean conductance the mapping keeps in the leak follows these images
  for (const auto& r : rates)
    for (float v : r) mean_rate += v / double(r.size() * rates.size());
  // The whole compiler: mapping, allocation, then quantisation with each neuron's core known.
  const NamedExpert expert = test_support::named_expert(synthetic_expert(test_support::hw_expert_shape(), prototypes));
  CompileOptions options;
  options.mapping.mean_input_rate_hz = mean_rate;
  const HardwareReport report = compile(std::span<const NamedExpert>(&expert, 1), builtin_profile(profile_name), options);
  const ExpertForms& forms = report.experts.front().forms;
  std::vector<std::int32_t> labels;  // synthetic neuron j follows image j mod 25
  for (std::size_t j = 0; j < forms.excitatory_size(); ++j) labels.push_back(std::int32_t(j % pixels.size()));
  Measured m{measure_fidelity(forms, rates, {}, 1, labels), forms.fixed.report};
  std::printf("profile %s, %zu Nordland queries, timer: %s\n%s", profile_name.c_str(), queries,
              forms.current.report.timer.c_str(), m.fidelity.to_table().c_str());
  const auto& t = m.quantisation.populations[0].thresholds;
  std::printf("excitatory thresholds: %zu distinct, %zu on the cores (at most %zu per core), max error %.3f mV, mean %.4f mV\n",
              t.distinct_float, t.distinct_fixed, t.max_distinct_per_core, t.max_abs_error_mv, t.mean_abs_error_mv);
  return m;
}

// The correlation a bound below needs; an undefined one (a side whose counts are all equal) fails.
double r(const CountComparison& c) {
  if (!c.correlation) ADD_FAILURE() << c.reference << " -> " << c.candidate << ": no correlation (counts all equal)";
  return c.correlation.value_or(std::nan(""));
}

}  // namespace

// Bounds: the noise floor is the float current model against itself on another Poisson draw of
// the same images; the integers must stay within 0.05 of it. Measured values are in docs/hardware.md.
TEST(ExpertFidelity, MappingAndQuantisationOnNordlandLoihi2) {
  const Measured m = measure("loihi2", 10);
  if (m.fidelity.presentations == 0) GTEST_SKIP() << "Nordland images not found under " << NEUROSHARD_SHARED_DATA;
  EXPECT_GT(m.fidelity.mapping.reference_spikes, 500u);
  EXPECT_GT(r(m.fidelity.mapping), 0.85);
  EXPECT_GT(r(m.fidelity.quantisation), r(m.fidelity.current_noise_floor) - 0.05);
  EXPECT_GT(r(m.fidelity.end_to_end), 0.85);
  EXPECT_GT(r(m.fidelity.noise_floor), 0.9);
  EXPECT_TRUE(m.quantisation.populations[0].thresholds.representable);
  // The conductance program needs no mapping: the integers stay at the conductance noise floor.
  ASSERT_TRUE(m.fidelity.conductance_quantisation);
  EXPECT_GT(r(*m.fidelity.conductance_quantisation), r(m.fidelity.noise_floor) - 0.05);
}

TEST(ExpertFidelity, MappingAndQuantisationOnNordlandLoihi1) {
  // No hold-off (the timer becomes a 63-step refractory hold) and 8 thresholds per core.
  const Measured m = measure("loihi1", 10);
  if (m.fidelity.presentations == 0) GTEST_SKIP() << "Nordland images not found under " << NEUROSHARD_SHARED_DATA;
  EXPECT_GT(r(m.fidelity.mapping), 0.8);
  EXPECT_GT(r(m.fidelity.quantisation), r(m.fidelity.current_noise_floor) - 0.05);
  EXPECT_GT(r(m.fidelity.end_to_end), 0.8);
  EXPECT_FALSE(m.quantisation.populations[0].thresholds.representable);
  EXPECT_LT(m.quantisation.populations[0].thresholds.max_abs_error_mv, 0.5);
  EXPECT_FALSE(m.fidelity.conductance_quantisation);  // fixed-function compartments only
}
