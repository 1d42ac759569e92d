#include "neuroshard/ensemble/ground_truth.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/scratch_folder.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"

namespace neuroshard::ensemble {
namespace {

std::vector<std::size_t> places_of(const GroundTruth& truth, std::size_t query) {
  const auto span = truth.correct_places(query);
  return {span.begin(), span.end()};
}

using Places = std::vector<std::size_t>;

TEST(GroundTruthIndexAligned, ToleranceWindowIsClippedAtTheEnds) {
  const GroundTruth truth = GroundTruth::index_aligned(4, 6, 1);
  EXPECT_EQ(truth.queries(), 4u);
  EXPECT_EQ(truth.places(), 6u);
  EXPECT_EQ(places_of(truth, 0), (Places{0, 1}));
  EXPECT_EQ(places_of(truth, 1), (Places{0, 1, 2}));
  EXPECT_EQ(places_of(truth, 3), (Places{2, 3, 4}));
  EXPECT_TRUE(truth.matches(3, 4));
  EXPECT_FALSE(truth.matches(3, 5));
  EXPECT_FALSE(truth.matches(0, 2));
}

TEST(GroundTruthIndexAligned, ToleranceZeroIsTheSamePlaceOnly) {
  const GroundTruth truth = GroundTruth::index_aligned(3, 3, 0);
  for (std::size_t q = 0; q < 3; ++q) {
    for (std::size_t p = 0; p < 3; ++p) EXPECT_EQ(truth.matches(q, p), q == p);
  }
}

TEST(GroundTruthIndexAligned, OffsetSelectsASubRange) {
  // Queries of places 2, 3, 4 against places 0..5.
  const GroundTruth later = GroundTruth::index_aligned(3, 6, 0, 2);
  EXPECT_EQ(places_of(later, 0), (Places{2}));
  EXPECT_EQ(places_of(later, 2), (Places{4}));
  // Queries of places -2 .. 1 (relative to the first place), tolerance 1.
  const GroundTruth earlier = GroundTruth::index_aligned(4, 6, 1, -2);
  EXPECT_EQ(places_of(earlier, 0), Places{});   // own place -2: window -3..-1
  EXPECT_EQ(places_of(earlier, 1), (Places{0}));  // own place -1: window -2..0
  EXPECT_EQ(places_of(earlier, 2), (Places{0, 1}));
  EXPECT_EQ(places_of(earlier, 3), (Places{0, 1, 2}));
}

TEST(GroundTruthIndexAligned, QueriesBeyondThePlacesHaveNoCorrectPlace) {
  const GroundTruth truth = GroundTruth::index_aligned(3, 2, 0);
  EXPECT_EQ(places_of(truth, 1), (Places{1}));
  EXPECT_EQ(places_of(truth, 2), Places{});
}

TEST(GroundTruthLists, SortsDeduplicatesAndValidates) {
  const GroundTruth truth(4, {{3, 1, 3}, {}});
  EXPECT_EQ(truth.queries(), 2u);
  EXPECT_EQ(places_of(truth, 0), (Places{1, 3}));
  EXPECT_EQ(places_of(truth, 1), Places{});
  EXPECT_THROW(GroundTruth(4, {{4}}), ParameterError);
  EXPECT_THROW(truth.matches(2, 0), ParameterError);
  EXPECT_THROW(truth.matches(0, 4), ParameterError);
}

class GroundTruthCsv : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = folder_ / name;
    std::ofstream(path) << text;
    return path;
  }

  // The message of the Error thrown by from_csv.
  static std::string error_of(const std::filesystem::path& file, std::size_t queries, std::size_t places) {
    try {
      GroundTruth::from_csv(file, queries, places);
    } catch (const DataError& error) {
      return error.what();
    }
    ADD_FAILURE() << "no error for " << file;
    return {};
  }

  test_support::ScratchFolder scratch_{"ground-truth"};
  const std::filesystem::path folder_ = scratch_.path();
};

TEST_F(GroundTruthCsv, ReadsZerosAndOnesWithBlanksAndATrailingNewline) {
  const auto file = write("gt.csv", "1,0,0,1\n0, 0 ,1,0\r\n0,0,0,0\n\n");
  const GroundTruth truth = GroundTruth::from_csv(file, 3, 4);
  EXPECT_EQ(truth.queries(), 3u);
  EXPECT_EQ(truth.places(), 4u);
  EXPECT_EQ(places_of(truth, 0), (Places{0, 3}));
  EXPECT_EQ(places_of(truth, 1), (Places{2}));
  EXPECT_EQ(places_of(truth, 2), Places{});
}

TEST_F(GroundTruthCsv, WrongNumberOfColumnsNamesFileAndBothShapes) {
  const auto file = write("narrow.csv", "1,0,0,0\n0,1,0,0\n0,0,1,0\n");
  const std::string message = error_of(file, 3, 5);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("holds 3 x 4"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 3 x 5"), std::string::npos) << message;
}

TEST_F(GroundTruthCsv, WrongNumberOfRowsNamesBothShapes) {
  const auto too_few = write("short.csv", "1,0\n0,1\n");
  std::string message = error_of(too_few, 3, 2);
  EXPECT_NE(message.find(too_few.string()), std::string::npos) << message;
  EXPECT_NE(message.find("holds 2 x 2, expected 3 x 2"), std::string::npos) << message;
  const auto too_many = write("long.csv", "1,0\n0,1\n0,0\n0,0\n");
  message = error_of(too_many, 2, 2);
  EXPECT_NE(message.find("holds 4 x 2, expected 2 x 2"), std::string::npos) << message;
}

TEST_F(GroundTruthCsv, RaggedRowIsNamed) {
  const auto file = write("ragged.csv", "1,0,0\n0,1\n0,0,1\n");
  const std::string message = error_of(file, 3, 3);
  EXPECT_NE(message.find("row 2 has 2 columns"), std::string::npos) << message;
}

TEST_F(GroundTruthCsv, ValueOtherThanZeroOrOneIsNamedByRowAndColumn) {
  const auto file = write("values.csv", "1,0,0\n0,1,2\n0,0,1\n");
  const std::string message = error_of(file, 3, 3);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("row 2, column 3 holds '2'"), std::string::npos) << message;
  const auto fraction = write("fraction.csv", "0.5,0\n0,1\n");
  EXPECT_NE(error_of(fraction, 2, 2).find("row 1, column 1 holds '0.5'"), std::string::npos);
  const auto empty_field = write("empty_field.csv", "1,,0\n");
  EXPECT_NE(error_of(empty_field, 1, 3).find("row 1, column 2 holds ''"), std::string::npos);
}

TEST_F(GroundTruthCsv, MissingFileIsNamed) {
  const auto file = folder_ / "absent.csv";
  EXPECT_NE(error_of(file, 1, 1).find(file.string()), std::string::npos);
}

}  // namespace
}  // namespace neuroshard::ensemble
