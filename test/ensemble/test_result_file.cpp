// results.json carries a format version and a checksum over its bytes: the checksum is the
// documented CRC-32 (checked with an independent implementation), and a changed, cut or
// checksum-less file, or one of another format version, is refused with the file's name.
#include "neuroshard/ensemble/result_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "../support/crc32.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/ground_truth.hpp"

namespace neuroshard::ensemble {
namespace {

namespace fs = std::filesystem;

std::vector<MethodResult> two_results() {
  Eigen::MatrixXd scores(3, 3);
  scores << 0.9, 0.1, 0.0,  //
      0.2, 0.3, 0.6,        //
      0.0, 0.0, 0.7;
  const GroundTruth truth = GroundTruth::index_aligned(3, 3, 0);
  MethodResult a{"corridor", "ensemble-snn", "same place index, tolerance 0", evaluate(scores, truth), {}, 3,
                 {{"train", 1.5}}, "0.1.0"};
  MethodResult b = a;
  b.method = "sad \"checksum\": \"crc32:00000000\"";  // a name that looks like the field must not confuse it
  b.evaluation = evaluate(Eigen::MatrixXd::Identity(3, 3), truth);
  return {a, b};
}

// The stored digits and the CRC-32 of the bytes with them zeroed, computed independently.
std::pair<std::string, std::string> stored_and_recomputed(std::string text) {
  const std::string field = "\"checksum\": \"crc32:";
  const std::size_t digits = text.rfind(field) + field.size();
  const std::string stored = text.substr(digits, 8);
  text.replace(digits, 8, "00000000");
  return {stored, fmt::format("{:08x}", testing::reference_crc32(text))};
}

class ResultFile : public ::testing::Test {
 protected:
  void SetUp() override {
    write_report(folder_, two_results());
    std::ifstream in(file_, std::ios::binary);
    text_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  void rewrite(const std::string& text) const { std::ofstream(file_, std::ios::binary | std::ios::trunc) << text; }
  std::string error() const {
    try {
      check_results_file(file_);
    } catch (const DataError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the results file was accepted";
    return {};
  }

  test_support::ScratchFolder scratch_{"result-file"};
  const fs::path folder_ = scratch_.path() / "report", file_ = folder_ / "results.json";
  std::string text_;
};

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST_F(ResultFile, ChecksumIsTheCrc32OfTheBytesWithItsDigitsZeroed) {
  const auto [stored, recomputed] = stored_and_recomputed(text_);
  EXPECT_EQ(stored, recomputed);
  EXPECT_NE(stored, "00000000");
  EXPECT_EQ(text_, results_file_text(two_results()));
  const auto document = check_results_file(file_);
  EXPECT_EQ(document.at("format"), "neuroshard-results");
  EXPECT_EQ(document.at("format_version"), 1);
  EXPECT_EQ(document.at("checksum"), "crc32:" + stored);
  ASSERT_EQ(document.at("results").size(), 2u);
  EXPECT_EQ(document.at("results")[1].at("method"), "sad \"checksum\": \"crc32:00000000\"");
}

TEST_F(ResultFile, AChangedNumberIsDetected) {
  std::string changed = text_;
  const std::size_t at = changed.find("\"seed\": 3");
  ASSERT_NE(at, std::string::npos);
  changed[at + 8] = '4';
  rewrite(changed);
  const std::string message = error();
  EXPECT_CONTAINS(message, file_.string());
  EXPECT_CONTAINS(message, "is corrupted or was edited");
}

TEST_F(ResultFile, ACutOrChecksumLessFileIsRefused) {
  rewrite(text_.substr(0, text_.size() / 2));
  EXPECT_CONTAINS(error(), "has no checksum");
  rewrite(text_.substr(0, text_.size() - 6));  // the checksum's last digits and the closing brace
  EXPECT_CONTAINS(error(), file_.string());
  rewrite(results_to_json(two_results()).dump(2));
  EXPECT_CONTAINS(error(), "has no checksum");
}

TEST_F(ResultFile, AnotherFormatVersionIsNamed) {
  std::string other = text_;
  other.replace(other.find("\"format_version\": 1"), 19, "\"format_version\": 2");
  const auto [stored, recomputed] = stored_and_recomputed(other);
  other.replace(other.rfind(stored), 8, recomputed);  // a well-formed file of version 2
  rewrite(other);
  EXPECT_CONTAINS(error(), "has format version 2; this build reads version 1");
}

TEST_F(ResultFile, AMissingFileIsNamed) {
  fs::remove(file_);
  EXPECT_CONTAINS(error(), "cannot open results file " + file_.string());
}

}  // namespace
}  // namespace neuroshard::ensemble
