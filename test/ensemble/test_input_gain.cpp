#include "neuroshard/ensemble/input_gain.hpp"

#include <gtest/gtest.h>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/expert_config.hpp"

namespace neuroshard::ensemble {
namespace {

PlaceImage filled(std::uint8_t value) {
  PlaceImage image;
  image.fill(value);
  return image;
}

TEST(InputGain, InverseMeanDifferenceNormalisedToMeanOne) {
  // Two calibration places. Pixel 0 differs by 10 and 30 (mean 20), pixel 1 not at all (taken as
  // 1), every other pixel by 4 both times. Inverses 1/20, 1, 1/4 (x 782); their mean
  // (0.05 + 1 + 195.5) / 784 = 196.55 / 784.
  PlaceImage r0 = filled(100), q0 = filled(104), r1 = filled(50), q1 = filled(46);
  r0[0] = 100, q0[0] = 110, r1[0] = 50, q1[0] = 20;
  r0[1] = q0[1] = 7, r1[1] = q1[1] = 9;
  const std::vector<PlaceImage> references{r0, r1}, queries{q0, q1};
  const std::vector<std::span<const PlaceImage>> traverses{references};
  const std::vector<float> gain = season_stable_gain(traverses, queries);
  ASSERT_EQ(gain.size(), 784u);
  const double mean = 196.55 / 784.0;
  EXPECT_FLOAT_EQ(gain[0], float(0.05 / mean));
  EXPECT_FLOAT_EQ(gain[1], float(1.0 / mean));
  for (std::size_t i = 2; i < gain.size(); ++i) ASSERT_FLOAT_EQ(gain[i], float(0.25 / mean)) << i;
  double sum = 0;
  for (float g : gain) sum += g;
  EXPECT_NEAR(sum / 784.0, 1.0, 1e-6);
}

TEST(InputGain, APowerSharpensTheGain) {
  // Differences 2 at pixel 0 and 4 elsewhere; power 2: inverses 1/4 and 1/16 (x 783), mean
  // (0.25 + 783 / 16) / 784.
  PlaceImage r = filled(10), q = filled(14);
  q[0] = 12;
  const std::vector<PlaceImage> references{r}, queries{q};
  const std::vector<std::span<const PlaceImage>> traverses{references};
  const std::vector<float> gain = season_stable_gain(traverses, queries, 2.0);
  const double mean = (0.25 + 783.0 / 16.0) / 784.0;
  EXPECT_FLOAT_EQ(gain[0], float(0.25 / mean));
  EXPECT_FLOAT_EQ(gain[1], float(0.0625 / mean));
  EXPECT_FLOAT_EQ(season_stable_gain(traverses, queries, 1.0)[0], float(0.5 / ((0.5 + 783.0 / 4.0) / 784.0)));
}

TEST(InputGain, AMaximumBoundsAPixelThatNeverChanged) {
  // Pixel 0 does not change (difference taken as 1), the others change by 16: unbounded gains
  // 1 / m and (1/16) / m with m = (1 + 783 / 16) / 784, about 15.7 and 0.981. Bounded by 3: 3 and
  // 0.981, then divided by their new mean (3 + 783 x 0.981) / 784.
  PlaceImage r = filled(10), q = filled(26);
  q[0] = 10;
  const std::vector<PlaceImage> references{r}, queries{q};
  const std::vector<std::span<const PlaceImage>> traverses{references};
  const double m = (1.0 + 783.0 / 16.0) / 784.0, other = (1.0 / 16.0) / m;
  EXPECT_FLOAT_EQ(season_stable_gain(traverses, queries)[0], float(1.0 / m));
  const std::vector<float> bounded = season_stable_gain(traverses, queries, 1.0, 3.0);
  const double mean = (3.0 + 783.0 * other) / 784.0;
  EXPECT_FLOAT_EQ(bounded[0], float(3.0 / mean));
  EXPECT_FLOAT_EQ(bounded[1], float(other / mean));
  EXPECT_THROW(season_stable_gain(traverses, queries, 1.0, 0.5), ParameterError);
}

TEST(InputGain, SeveralReferenceTraversesAverage) {
  // Pixel 0 differs by 2 in one reference and 6 in the other: mean 4, like every other pixel.
  PlaceImage a = filled(10), b = filled(10), q = filled(14);
  a[0] = 12, b[0] = 20;
  const std::vector<PlaceImage> ra{a}, rb{b}, queries{q};
  const std::vector<std::span<const PlaceImage>> traverses{ra, rb};
  for (float g : season_stable_gain(traverses, queries)) ASSERT_FLOAT_EQ(g, 1.f);
}

TEST(InputGain, BadInputNamesWhatIsWrong) {
  const std::vector<PlaceImage> one{filled(1)}, two{filled(1), filled(2)};
  const std::vector<std::span<const PlaceImage>> none, traverses{two};
  try {
    season_stable_gain(traverses, one);
    FAIL() << "mismatched lengths accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("reference traverse 0 has 2 calibration places, the queries 1"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(season_stable_gain(none, one), ParameterError);
}

TEST(InputGain, RatesCarryTheGainAndTheRuleEntersTheTrainingHash) {
  ExpertConfig config;
  PlaceImage image = filled(100);
  image[3] = 40;
  const std::vector<float> plain = input_rates(image, config);
  EXPECT_FLOAT_EQ(plain[0], 25.f);
  EXPECT_FLOAT_EQ(plain[3], 10.f);
  const std::uint64_t reference_hash = config.training_hash();
  config.input_gain_rule = InputGain::Calibrated;
  config.input_gain.assign(784, 1.f);
  config.input_gain[3] = 1.5f;
  const std::vector<float> gained = input_rates(image, config);
  EXPECT_FLOAT_EQ(gained[0], 25.f);
  EXPECT_FLOAT_EQ(gained[3], 15.f);
  EXPECT_NE(config.training_hash(), reference_hash);
  EXPECT_NE(config.describe_training().find("input_gain=calibrated"), std::string::npos);
  const std::uint64_t power_one = config.training_hash();
  config.input_gain_power = 2;
  EXPECT_NE(config.training_hash(), power_one);
}

TEST(InputGain, AnExpertRefusesARuleWithoutItsGains) {
  ExpertConfig config;
  config.input_gain_rule = InputGain::Calibrated;
  const ExpertModel model = initial_expert(config, 1, 0, 0, 1);
  try {
    ExpertNetwork network(config, model, Pass::Record);
    FAIL() << "an expert without its gains was built";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("input gain 'calibrated' holds 0 values, expected one per pixel (784)"),
              std::string::npos)
        << e.what();
  }
}

TEST(InputGain, AGainedImageDrivesTheExpertLikeTheScaledImage) {
  // A gain of 0.5 on an image of 200s gives the rates of an image of 100s (25 Hz, exactly), so
  // the same expert with the same seed answers with the same spikes.
  ExpertConfig plain;
  ExpertConfig gained = plain;
  gained.input_gain_rule = InputGain::Calibrated;
  gained.input_gain.assign(784, 0.5f);
  const ExpertModel model = initial_expert(plain, 3, 0, 0, 1);
  ExpertNetwork a(plain, model, Pass::Record), b(gained, model, Pass::Record);
  const auto sa = a.present(filled(100), false);
  const std::vector<std::uint32_t> ca(sa.begin(), sa.end());
  const auto sb = b.present(filled(200), false);
  const std::vector<std::uint32_t> cb(sb.begin(), sb.end());
  EXPECT_EQ(ca, cb);
  std::uint64_t spikes = 0;
  for (auto c : ca) spikes += c;
  EXPECT_GT(spikes, 0u);
}

// On-off coding: pixel p gives an on input 2 max(p - 127.5, 0) / intensity and an off input
// 2 max(127.5 - p, 0) / intensity (pixel i's off input is input 784 + i), both times the pixel's gain.
TEST(InputCoding, OnOffGivesEachPixelAnOnAndAnOffInput) {
  ExpertConfig config;  // intensity 4
  config.input_coding = InputCoding::OnOff;
  config.inputs = 1568;
  PlaceImage image = filled(128);
  image[0] = 0, image[1] = 127, image[2] = 128, image[3] = 255;
  const std::vector<float> rates = input_rates(image, config);
  ASSERT_EQ(rates.size(), 1568u);
  constexpr std::size_t kOff = 784;
  EXPECT_FLOAT_EQ(rates[0], 0.f);  // 0: 2 x 127.5 below mid-grey
  EXPECT_FLOAT_EQ(rates[kOff + 0], 63.75f);
  EXPECT_FLOAT_EQ(rates[1], 0.f);  // 127: 2 x 0.5 below
  EXPECT_FLOAT_EQ(rates[kOff + 1], 0.25f);
  EXPECT_FLOAT_EQ(rates[2], 0.25f);  // 128: 2 x 0.5 above
  EXPECT_FLOAT_EQ(rates[kOff + 2], 0.f);
  EXPECT_FLOAT_EQ(rates[3], 63.75f);  // 255: 2 x 127.5 above
  EXPECT_FLOAT_EQ(rates[kOff + 3], 0.f);
  for (std::size_t i = 4; i < 784; ++i) {
    ASSERT_FLOAT_EQ(rates[i], 0.25f) << i;
    ASSERT_FLOAT_EQ(rates[kOff + i], 0.f) << i;
  }
  config.intensity = 2;
  EXPECT_FLOAT_EQ(input_rates(image, config)[kOff + 0], 127.5f);
  EXPECT_FLOAT_EQ(input_rates(image, config)[3], 127.5f);

  // A pixel's gain weighs both its inputs.
  config.intensity = 4;
  config.input_gain_rule = InputGain::Calibrated;
  config.input_gain.assign(784, 1.f);
  config.input_gain[0] = 2.f, config.input_gain[1] = 0.5f, config.input_gain[2] = 3.f, config.input_gain[3] = 1.5f;
  const std::vector<float> gained = input_rates(image, config);
  ASSERT_EQ(gained.size(), 1568u);
  EXPECT_FLOAT_EQ(gained[0], 0.f);
  EXPECT_FLOAT_EQ(gained[kOff + 0], 127.5f);
  EXPECT_FLOAT_EQ(gained[1], 0.f);
  EXPECT_FLOAT_EQ(gained[kOff + 1], 0.125f);
  EXPECT_FLOAT_EQ(gained[2], 0.75f);
  EXPECT_FLOAT_EQ(gained[kOff + 2], 0.f);
  EXPECT_FLOAT_EQ(gained[3], 95.625f);
  EXPECT_FLOAT_EQ(gained[kOff + 3], 0.f);
  EXPECT_FLOAT_EQ(gained[4], 0.25f);
  // One gain per pixel, not per input.
  config.input_gain.assign(1568, 1.f);
  try {
    input_rates(image, config);
    ADD_FAILURE() << "a gain per input was taken for one per pixel";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("1568 input gains, expected one per pixel (784)"), std::string::npos)
        << e.what();
  }
}

TEST(InputCoding, TheCodingEntersTheTrainingHash) {
  ExpertConfig intensity, on_off;
  on_off.input_coding = InputCoding::OnOff;
  on_off.inputs = 1568;
  EXPECT_NE(on_off.training_hash(), intensity.training_hash());
  EXPECT_NE(on_off.describe_training().find("input_coding=on-off"), std::string::npos);
  EXPECT_EQ(intensity.describe_training().find("input_coding"), std::string::npos);  // hashes of before the variant
  EXPECT_EQ(to_string(InputCoding::OnOff), "on-off");
}

TEST(InputCoding, ABlackImageDrivesAnOnOffExpertThroughItsOffInputs) {
  // Intensity coding gives a black image no input at all; on-off coding gives it the off inputs
  // at 63.75 Hz, and the expert (of 1568 inputs, with a gain per pixel) answers.
  ExpertConfig intensity;
  intensity.excitatory = 10;
  ExpertConfig on_off = intensity;
  on_off.input_coding = InputCoding::OnOff;
  on_off.inputs = 1568;
  on_off.input_gain_rule = InputGain::Calibrated;
  on_off.input_gain.assign(784, 1.f);
  const auto spikes_of = [](const ExpertConfig& config) {
    const ExpertModel model = initial_expert(config, 3, 0, 0, 1);
    EXPECT_EQ(std::size_t(model.weights.rows()), config.inputs);
    ExpertNetwork network(config, model, Pass::Record);
    std::uint64_t spikes = 0;
    for (auto c : network.present(filled(0), false)) spikes += c;
    return spikes;
  };
  EXPECT_EQ(spikes_of(intensity), 0u);
  EXPECT_GT(spikes_of(on_off), 0u);
}

}  // namespace
}  // namespace neuroshard::ensemble
