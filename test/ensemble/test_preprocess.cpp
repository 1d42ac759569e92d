// Pre-processing: patch normalisation against hand-worked values, the whole chain against
// pixels computed by cv2 + numpy (test/fixtures/preprocess), and the errors a user can meet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/preprocess.hpp"

namespace ns = neuroshard;
namespace ens = neuroshard::ensemble;
namespace fs = std::filesystem;

namespace {

const fs::path kData = NEUROSHARD_SHARED_DATA;
const fs::path kFixtures = fs::path(NEUROSHARD_FIXTURES) / "preprocess";

using neuroshard::test_support::message_of;
using neuroshard::test_support::ScratchFolder;

ens::PlaceImage read_fixture(const fs::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in) << "missing fixture " << file;
  ens::PlaceImage pixels{};
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    int value = -1;
    in >> value;
    EXPECT_TRUE(in && value >= 0 && value <= 255) << file << ": pixel " << i;
    pixels[i] = static_cast<std::uint8_t>(value);
  }
  int extra = 0;
  EXPECT_FALSE(in >> extra) << file << " holds more than " << pixels.size() << " pixels";
  return pixels;
}

}  // namespace

// A binary image, 4 rows x 5 columns, of 0 and 200. A window of n pixels of which k are 200 has
// mean 200 k/n and population std 200 sqrt(k (n-k)) / n, so a 200 pixel normalises to
// +sqrt((n-k)/k) and a 0 pixel to -sqrt(k/(n-k)). With a 3x3 patch:
//      0   0   0 200 200
//      0 200   0 200 200
//      0   0   0   0   0
//      0   0   0   0   0
TEST(PatchNormalise, BinaryImageMatchesHandWorkedValues) {
  const std::vector<std::uint8_t> image{0, 0,   0, 200, 200,  //
                                        0, 200, 0, 200, 200,  //
                                        0, 0,   0, 0,   0,    //
                                        0, 0,   0, 0,   0};
  const std::vector<double> out = ens::patch_normalise(image, 4, 5, 3);
  ASSERT_EQ(out.size(), 20u);
  auto at = [&](int r, int c) { return out[r * 5 + c]; };
  // (0,0) = 0: corner window rows 0-1, columns 0-1 = {0,0,0,200}: n=4, k=1 -> -sqrt(1/3).
  EXPECT_NEAR(at(0, 0), -std::sqrt(1.0 / 3.0), 1e-12);
  // (1,0) = 0: edge window rows 0-2, columns 0-1, one 200 among 6 -> -sqrt(1/5).
  EXPECT_NEAR(at(1, 0), -std::sqrt(1.0 / 5.0), 1e-12);
  // (0,2) = 0: rows 0-1, columns 1-3 = {0,0,200, 200,0,200}: mean 100, std 100 -> exactly -1.
  EXPECT_EQ(at(0, 2), -1.0);
  // (1,1) = 200: full window, one 200 among 9 -> +sqrt(8), clipped to 1.
  EXPECT_EQ(at(1, 1), 1.0);
  // (1,3) = 200: rows 0-2, columns 2-4, four 200 among 9 -> +sqrt(5/4), clipped to 1.
  EXPECT_EQ(at(1, 3), 1.0);
  // (2,1) = 0: rows 1-3, columns 0-2, one 200 among 9 -> -sqrt(1/8).
  EXPECT_NEAR(at(2, 1), -std::sqrt(1.0 / 8.0), 1e-12);
  // (2,3) = 0: rows 1-3, columns 2-4, two 200 among 9 -> -sqrt(2/7).
  EXPECT_NEAR(at(2, 3), -std::sqrt(2.0 / 7.0), 1e-12);
  // (2,4) = 0: rows 1-3, columns 3-4, two 200 among 6 -> -sqrt(2/4).
  EXPECT_NEAR(at(2, 4), -std::sqrt(0.5), 1e-12);
  // (0,4) = 200 and (3,4) = 0 sit in constant windows: std 0 gives 0.
  EXPECT_EQ(at(0, 4), 0.0);
  EXPECT_EQ(at(3, 4), 0.0);

  // 8 bits: uint8(255 (1 + v) / 2), truncated.
  const std::vector<std::uint8_t> bytes = ens::patch_normalise_8bit(image, 4, 5, 3);
  auto byte = [&](int r, int c) { return static_cast<int>(bytes[r * 5 + c]); };
  EXPECT_EQ(byte(0, 0), 53);   // 255 (1 - 0.577350) / 2 = 53.89
  EXPECT_EQ(byte(1, 0), 70);   // 255 (1 - 0.447214) / 2 = 70.48
  EXPECT_EQ(byte(0, 2), 0);    // -1
  EXPECT_EQ(byte(1, 1), 255);  // +1
  EXPECT_EQ(byte(2, 1), 82);   // 255 (1 - 0.353553) / 2 = 82.42
  EXPECT_EQ(byte(2, 3), 59);   // 255 (1 - 0.534522) / 2 = 59.35
  EXPECT_EQ(byte(2, 4), 37);   // 255 (1 - 0.707107) / 2 = 37.34
  EXPECT_EQ(byte(3, 4), 127);  // 255 / 2 = 127.5
}

// A 2x2 image with a 3x3 patch: every window is clipped to the whole image {1,2,3,6}: mean 3,
// deviations -2,-1,0,3, squares 4+1+0+9 = 14, variance 14/4 = 3.5, std sqrt(3.5).
TEST(PatchNormalise, WindowLargerThanImageIsClippedToIt) {
  const std::vector<std::uint8_t> image{1, 2, 3, 6};
  const std::vector<double> out = ens::patch_normalise(image, 2, 2, 3);
  EXPECT_EQ(out[0], -1.0);                              // -2/1.8708 = -1.069, clipped
  EXPECT_NEAR(out[1], -1.0 / std::sqrt(3.5), 1e-12);   // -0.534522
  EXPECT_EQ(out[2], 0.0);                               // the pixel equals the mean
  EXPECT_EQ(out[3], 1.0);                               // 3/1.8708 = 1.604, clipped
  EXPECT_EQ(ens::patch_normalise_8bit(image, 2, 2, 3), (std::vector<std::uint8_t>{0, 59, 127, 255}));
  // A window as large as the image, taken by a 5x5 patch, gives the same numbers.
  EXPECT_EQ(ens::patch_normalise(image, 2, 2, 5), out);
}

TEST(PatchNormalise, ConstantImageAndUnitPatchGiveMidGrey) {
  const std::vector<std::uint8_t> constant(6 * 7, 93);
  for (std::uint8_t pixel : ens::patch_normalise_8bit(constant, 6, 7, 7)) EXPECT_EQ(pixel, 127);
  // A 1x1 window holds only the pixel itself: std 0 everywhere.
  const std::vector<std::uint8_t> varied{0, 50, 255, 7, 8, 9};
  for (double value : ens::patch_normalise(varied, 2, 3, 1)) EXPECT_EQ(value, 0.0);
}

TEST(PatchNormalise, EightBitConversionTruncates) {
  EXPECT_EQ(ens::to_8bit(-1.0), 0);
  EXPECT_EQ(ens::to_8bit(0.0), 127);  // 127.5
  EXPECT_EQ(ens::to_8bit(1.0), 255);
  EXPECT_EQ(ens::to_8bit(0.999), 254);  // 254.87
  EXPECT_EQ(ens::to_8bit(-0.999), 0);   // 0.1275
}

TEST(PatchNormalise, RejectsBadShapesAndPatches) {
  const std::vector<std::uint8_t> image(12, 1);
  EXPECT_THROW(ens::patch_normalise(image, 3, 4, 4), ns::ParameterError);  // even patch
  EXPECT_THROW(ens::patch_normalise(image, 3, 4, 0), ns::ParameterError);
  EXPECT_THROW(ens::patch_normalise(image, 3, 5, 3), ns::ParameterError);  // 15 pixels expected
  EXPECT_THROW(ens::validate(ens::PreprocessConfig{.side = 0}), ns::ParameterError);
  EXPECT_THROW(ens::validate(ens::PreprocessConfig{.patch = 6}), ns::ParameterError);
  EXPECT_NO_THROW(ens::validate(ens::PreprocessConfig{}));
}

// The fixtures were written by test/fixtures/preprocess/make_fixture.py (see its README.md).
TEST(PreprocessImage, MatchesOpenCvAndNumpyPixelForPixel) {
  for (const char* relative :
       {"nordland/summer/images-05000.png", "nordland/winter/images-05000.png", "corridor/ref/0000050.jpg"}) {
    std::string fixture_name = relative;
    std::replace(fixture_name.begin(), fixture_name.end(), '/', '-');
    const ens::PlaceImage expected = read_fixture(kFixtures / (fixture_name + ".txt"));
    const ens::PreprocessedImage actual = ens::preprocess_image_file(kData / relative);
    int differing = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) differing += actual.pixels[i] != expected[i];
    EXPECT_EQ(differing, 0) << relative;
    EXPECT_EQ(ens::preprocess_image(kData / relative), actual.pixels);
  }
}

TEST(PreprocessImage, ReportsTheSourceSize) {
  const ens::SourceSize nordland = ens::preprocess_image_file(kData / "nordland/summer/images-05000.png").source;
  EXPECT_EQ(nordland, (ens::SourceSize{64, 32}));
  const ens::SourceSize corridor = ens::preprocess_image_file(kData / "corridor/query/0000000.jpg").source;
  EXPECT_EQ(corridor, (ens::SourceSize{160, 120}));
}

TEST(PreprocessImage, ErrorsNameTheFile) {
  ScratchFolder folder("preprocess-errors");
  const fs::path missing = folder.path() / "images-00001.png";
  EXPECT_NE(message_of<ens::DataError>([&] { ens::preprocess_image(missing); }).find(missing.string()),
            std::string::npos);

  const fs::path text = folder.path() / "notes.png";
  std::ofstream(text) << "this is not a PNG\n";
  const std::string not_image = message_of<ens::DataError>([&] { ens::preprocess_image(text); });
  EXPECT_NE(not_image.find(text.string()), std::string::npos) << not_image;
  EXPECT_NE(not_image.find("not an image"), std::string::npos) << not_image;

  const std::string is_folder = message_of<ens::DataError>([&] { ens::preprocess_image(folder.path()); });
  EXPECT_NE(is_folder.find(folder.path().string()), std::string::npos) << is_folder;

  const fs::path locked = folder.path() / "locked.png";
  fs::copy_file(kData / "nordland/summer/images-05000.png", locked);
  fs::permissions(locked, fs::perms::none);
  if (::geteuid() != 0) {  // permissions do not stop the superuser
    const std::string unreadable = message_of<ens::DataError>([&] { ens::preprocess_image(locked); });
    EXPECT_NE(unreadable.find(locked.string()), std::string::npos) << unreadable;
    EXPECT_NE(unreadable.find("cannot be opened"), std::string::npos) << unreadable;
  }
  fs::permissions(locked, fs::perms::owner_all);
}

TEST(PreprocessImage, OnlyTheTwentyEightPixelSideFitsAPlaceImage) {
  EXPECT_THROW(ens::preprocess_image(kData / "nordland/summer/images-05000.png", {.side = 32}), ns::ParameterError);
}

TEST(RateCoding, PixelOverIntensityInHertz) {
  ens::PlaceImage image{};
  image[0] = 255;
  image[1] = 4;
  image[783] = 1;
  const std::vector<float> rates = ens::rates_hz(image);
  ASSERT_EQ(rates.size(), 784u);
  EXPECT_FLOAT_EQ(rates[0], 63.75f);
  EXPECT_FLOAT_EQ(rates[1], 1.0f);
  EXPECT_FLOAT_EQ(rates[2], 0.0f);
  EXPECT_FLOAT_EQ(rates[783], 0.25f);
  EXPECT_FLOAT_EQ(ens::rates_hz(image, 2.0)[0], 127.5f);
  EXPECT_THROW(ens::rates_hz(image, 0.0), ns::ParameterError);
}
