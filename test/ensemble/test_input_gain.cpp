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
    EXPECT_NE(std::string(e.what()).find("input gain 'calibrated' holds 0 values, expected one per input (784)"),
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

}  // namespace
}  // namespace neuroshard::ensemble
