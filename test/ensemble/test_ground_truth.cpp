#include "neuroshard/ensemble/ground_truth.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/npy_file.hpp"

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

// The fixtures of test/fixtures/npy (make_fixtures.py): every valid one holds 4 queries over 3
// places, query 0 -> places 0 and 1, query 1 -> place 1, query 2 -> none, query 3 -> places 1, 2.
namespace npy_fixtures {

std::filesystem::path fixture(const char* name) { return std::filesystem::path(NEUROSHARD_FIXTURES) / "npy" / name; }

void expect_the_fixture_truth(const GroundTruth& truth) {
  EXPECT_EQ(truth.queries(), 4u);
  EXPECT_EQ(truth.places(), 3u);
  EXPECT_EQ(places_of(truth, 0), (Places{0, 1}));
  EXPECT_EQ(places_of(truth, 1), (Places{1}));
  EXPECT_EQ(places_of(truth, 2), Places{});
  EXPECT_EQ(places_of(truth, 3), (Places{1, 2}));
}

std::string refusal(const char* name, std::size_t queries = 4, std::size_t places = 3) {
  return test_support::message_of<DataError>([&] { GroundTruth::from_npy(fixture(name), queries, places); });
}

TEST(GroundTruthFromNpy, ReadsVprBenchsRowsOfQueryIndexAndPlaces) {
  expect_the_fixture_truth(GroundTruth::from_npy(fixture("vpr_bench_pairs.npy"), 4, 3));
}

TEST(GroundTruthFromNpy, ReadsOneListAQueryWithNumpyScalarsAndArrays) {
  expect_the_fixture_truth(GroundTruth::from_npy(fixture("vpr_bench_lists.npy"), 4, 3));
}

TEST(GroundTruthFromNpy, ReadsBoolIntegerAndFortranOrderPlacesByQueries) {
  for (const char* name : {"places_by_queries_bool.npy", "places_by_queries_int.npy", "places_by_queries_fortran.npy"}) {
    SCOPED_TRACE(name);
    expect_the_fixture_truth(GroundTruth::from_npy(fixture(name), 4, 3));
  }
}

TEST(GroundTruthFromNpy, WhatAnEvaluationWritesReadsBackTheSame) {
  const test_support::ScratchFolder scratch("npy-truth");
  const GroundTruth truth = GroundTruth::index_aligned(7, 5, 1, -1);
  write_npy(scratch.path() / "truth.npy", truth.places_by_queries(), truth.places(), truth.queries());
  const GroundTruth back = GroundTruth::from_npy(scratch.path() / "truth.npy", 7, 5);
  for (std::size_t q = 0; q < 7; ++q) EXPECT_EQ(places_of(back, q), places_of(truth, q)) << "query " << q;
}

TEST(GroundTruthFromNpy, RefusesOtherFilesNamingTheFileAndTheReason) {
  const std::pair<const char*, const char*> cases[] = {
      {"float.npy", "dtype '<f4', expected bool or integers"},
      {"value_two.npy", "place 0, query 0 holds 2, expected 0 or 1"},
      {"queries_by_places.npy", "shape (4, 3), expected (3, 4): places x queries"},
      {"wrong_query_index.npy", "row 1 starts with query index 5, expected 1"},
      {"place_out_of_range.npy", "query 3 lists place 3, expected a place in 0 .. 2"},
      {"three_rows.npy", "object array of shape (3, 2), expected (4, 2) or (4,)"},
      {"strings.npy", "holds str 'a' where an integer was expected"},
      {"truncated.npy", "shorter than its .npy header says"},
      {"not_npy.npy", "is not a .npy file"},
  };
  for (const auto& [name, reason] : cases) {
    const std::string message = refusal(name);
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
  EXPECT_NE(refusal("missing.npy").find("cannot open"), std::string::npos);
}

TEST(GroundTruthFromNpy, APickleNamingAnythingButNumpysArraysIsRefusedAndNotRun) {
  const test_support::ScratchFolder scratch("npy-forbidden");
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(scratch.path());  // where the pickle's command would leave its file
  const std::string message = refusal("forbidden_global.npy");
  std::filesystem::current_path(before);
  EXPECT_NE(message.find("only numpy's array classes are allowed"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "forbidden-global-ran"));
}

}  // namespace npy_fixtures

}  // namespace
}  // namespace neuroshard::ensemble
