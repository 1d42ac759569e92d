// VPR-Bench folders: images in integer order, the calibration block's size, the protocol made of
// a folder, and the folders refused by name.
#include "neuroshard/ensemble/vpr_bench.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/ensemble/ground_truth.hpp"
#include "neuroshard/ensemble/npy_file.hpp"

namespace neuroshard::ensemble {
namespace {

namespace fs = std::filesystem;

class VprBench : public ::testing::Test {
 protected:
  // Files named as images (their bytes are never read here) and a bool ground truth.
  void make(const std::vector<std::string>& names, std::size_t places) {
    for (const char* part : {"ref", "query"}) {
      fs::create_directories(folder() / part);
      for (const std::string& name : names) std::ofstream(folder() / part / name) << "image";
    }
    std::ofstream(folder() / "ref" / "ReadMe.txt") << "not an image";
    const GroundTruth truth = GroundTruth::index_aligned(places, places, 1);
    write_npy(folder() / kVprBenchTruthFile, truth.places_by_queries(), places, places);
  }
  std::vector<std::string> numbered(std::size_t count, const std::string& extension = ".jpg") {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < count; ++i) names.push_back(std::to_string(i) + extension);
    return names;
  }
  fs::path folder() const { return scratch_.path() / "corridor"; }
  std::string refusal() {
    return test_support::message_of<DataError>([&] { open_vpr_bench(folder()); });
  }

  test_support::ScratchFolder scratch_{"vpr-bench"};
};

TEST_F(VprBench, CalibrationIsTwentyPercentInBlocksOf25) {
  EXPECT_EQ(vpr_bench_calibration_places(111), 25u);   // 22.2 -> 25
  EXPECT_EQ(vpr_bench_calibration_places(60), 25u);    // at least one block
  EXPECT_EQ(vpr_bench_calibration_places(1000), 200u);
  EXPECT_EQ(vpr_bench_calibration_places(2760), 550u);  // 552 -> 550
  EXPECT_NE(test_support::message_of<DataError>([] { vpr_bench_calibration_places(25); }).find("holds 25 places"),
            std::string::npos);
}

TEST_F(VprBench, ImagesAreInIntegerOrderAndTheProtocolReadsTheFolders) {
  make(numbered(30), 30);
  const VprBenchFolder data = open_vpr_bench(folder());
  ASSERT_EQ(data.references.size(), 30u);
  EXPECT_EQ(data.references[9].filename(), "9.jpg");
  EXPECT_EQ(data.references[10].filename(), "10.jpg");  // not "10.jpg" before "2.jpg"
  const ProtocolConfig c = vpr_bench_protocol(data, ProtocolConfig{}, scratch_.path() / "lists");
  EXPECT_EQ(c.protocol, "vpr-bench-corridor");
  EXPECT_EQ(c.calibration.first, 0u);
  EXPECT_EQ(c.calibration.last, 25u);
  EXPECT_EQ(c.test.first, 25u);
  EXPECT_EQ(c.test.last, 30u);
  ASSERT_TRUE(c.truth_file.has_value());
  EXPECT_EQ(c.truth_file->filename(), kVprBenchTruthFile);
  ASSERT_EQ(c.references.size(), 1u);
  EXPECT_EQ(c.references[0].folder, "ref");
  EXPECT_EQ(c.references[0].pattern, "*.jpg");
  EXPECT_EQ(c.query.folder, "query");
  EXPECT_FALSE(fs::exists(scratch_.path() / "lists")) << "one extension: nothing written";
}

TEST_F(VprBench, ImagesOfSeveralExtensionsAreReadFromListsInIntegerOrder) {
  std::vector<std::string> names = numbered(29);
  names.push_back("29.png");
  make(names, 30);
  const ProtocolConfig c = vpr_bench_protocol(open_vpr_bench(folder()), ProtocolConfig{}, scratch_.path() / "lists");
  ASSERT_EQ(c.references.size(), 1u);
  EXPECT_EQ(c.references[0].list, fs::absolute(scratch_.path() / "lists" / "reference.txt"));
  std::ifstream list(c.references[0].list);
  std::vector<std::string> lines;
  for (std::string line; std::getline(list, line);)
    if (!line.starts_with("#")) lines.push_back(line);
  ASSERT_EQ(lines.size(), 30u);
  EXPECT_EQ(fs::path(lines[2]).filename(), "2.jpg");
  EXPECT_EQ(fs::path(lines[29]).filename(), "29.png");
}

TEST_F(VprBench, BadFoldersAreRefusedByName) {
  make(numbered(30), 30);
  std::ofstream(folder() / "ref" / "cover.jpg") << "image";
  EXPECT_NE(refusal().find("image cover.jpg is not named by an integer"), std::string::npos) << refusal();
  fs::remove(folder() / "ref" / "cover.jpg");
  std::ofstream(folder() / "ref" / "007.jpg") << "image";
  EXPECT_NE(refusal().find("images 007.jpg and 7.jpg are named by the same integer"), std::string::npos) << refusal();
  fs::remove(folder() / "ref" / "007.jpg");
  fs::rename(folder() / "query" / "3.jpg", folder() / "query" / "3.png");
  EXPECT_NE(refusal().find("image 3 is 3.jpg in ref/ but 3.png in query/"), std::string::npos) << refusal();
  fs::remove(folder() / "query" / "3.png");
  EXPECT_NE(refusal().find("ref/ holds 30 images and query/ 29"), std::string::npos) << refusal();
  std::ofstream(folder() / "query" / "3.jpg") << "image";
  fs::remove(folder() / kVprBenchTruthFile);
  EXPECT_NE(refusal().find((folder() / kVprBenchTruthFile).string() + " is missing"), std::string::npos) << refusal();
  const GroundTruth small = GroundTruth::index_aligned(20, 20, 0);
  write_npy(folder() / kVprBenchTruthFile, small.places_by_queries(), 20, 20);
  EXPECT_NE(refusal().find("shape (20, 20), expected (30, 30)"), std::string::npos) << refusal();
  fs::remove_all(folder() / "query");
  EXPECT_NE(refusal().find((folder() / "query").string() + " is missing"), std::string::npos) << refusal();
}

}  // namespace
}  // namespace neuroshard::ensemble
