// Every way bad input can reach `neuroshard vpr`, tried on the built program: each must end with a
// non-zero status and one error line that names the file, field or value at fault and what was
// expected, and must leave no results.json (nor any temporary file) behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/crc32.hpp"
#include "program.hpp"

namespace neuroshard::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kCorridor = fs::path(NEUROSHARD_SHARED_DATA) / "corridor";
const fs::path kNordlandImage = fs::path(NEUROSHARD_SHARED_DATA) / "nordland" / "summer" / "images-00500.png";
constexpr int kPlaces = 12;

std::string image_name(int place) { return fmt::format("{:07d}.jpg", place); }

// 12 Corridor places (reference and query), 4 calibration places and 6 test places, tiny experts.
std::string config_text(const fs::path& root) {
  return CorridorConfig{.protocol = "bad-input",
                        .seed = 5,
                        .root = root,
                        .test_end = 10,
                        .block_size = 3,
                        .excitatory = 12,
                        .epochs = 2,
                        .assignment_epochs = 1,
                        .initial_rest_ms = 50,
                        .theta_h_grid = {0, 2}}
      .text();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("'" + from + "' is not in the text");
  return text.replace(at, from.size(), to);
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

std::vector<fs::path> files_ending(const fs::path& folder, const std::string& extension) {
  std::vector<fs::path> found;
  if (!fs::exists(folder)) return found;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.path().extension() == extension) found.push_back(entry.path());
  return found;
}

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("neuroshard-bad-input-" + std::to_string(::getpid()));
    fs::remove_all(suite_);
    make_data(suite_ / "data");
    write_text(suite_ / "good.toml", config_text(suite_ / "data"));
  }
  static void TearDownTestSuite() { fs::remove_all(suite_); }

  static void make_data(const fs::path& root) {
    for (const char* traverse : {"ref", "query"}) {
      fs::create_directories(root / traverse);
      for (int place = 0; place < kPlaces; ++place)
        fs::copy_file(kCorridor / traverse / image_name(place), root / traverse / image_name(place));
    }
  }

  void SetUp() override {
    folder_ = suite_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(folder_);
    out_ = folder_ / "out";
  }

  // A private copy of the data and a configuration reading it.
  fs::path own_data() {
    make_data(folder_ / "data");
    return folder_ / "data";
  }
  fs::path config_file(const std::string& text, const std::string& name = "cfg.toml") {
    write_text(folder_ / name, text);
    return folder_ / name;
  }
  // A copy of a finished output folder (with its results from the good run), for the cases that
  // spoil a model file. The good run is made once per process, when first needed.
  void copy_trained_out() {
    static const bool trained = [] {
      const Finished good = run_program({"vpr", "run", "--config", (suite_ / "good.toml").string(), "--out",
                                         (suite_ / "trained").string(), "--threads", "1", "--no-progress"},
                                        suite_ / "logs");
      EXPECT_EQ(good.exit_code, 0) << good.err;
      return good.exit_code == 0 && fs::exists(suite_ / "trained" / "results.json");
    }();
    ASSERT_TRUE(trained) << "the good run failed";
    fs::copy(suite_ / "trained", out_, fs::copy_options::recursive);
  }

  // Runs `neuroshard vpr <stage>` on `config` into out_.
  Finished run(const fs::path& config, const std::vector<std::string>& extra = {}, const std::string& stage = "run") {
    std::vector<std::string> args{"vpr", stage, "--config", config.string(), "--out", out_.string(), "--threads", "1",
                                  "--no-progress"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_program(args, folder_ / "logs");
  }

  // The run was refused as it should be: non-zero status, one error line holding every `part`,
  // and no results or temporary files left.
  void expect_refused(const Finished& f, const std::vector<std::string>& parts, int status = 1) {
    EXPECT_EQ(f.signal, 0);
    EXPECT_EQ(f.exit_code, status) << f.err;
    const std::vector<std::string> lines = f.message_lines();
    ASSERT_EQ(lines.size(), 1u) << "expected one error line, stderr was:\n" << f.err;
    EXPECT_EQ(lines[0].rfind("neuroshard: error: ", 0), 0u) << lines[0];
    for (const std::string& part : parts) EXPECT_NE(lines[0].find(part), std::string::npos) << lines[0];
    EXPECT_FALSE(fs::exists(out_ / "results.json")) << "a refused run left results.json";
    EXPECT_TRUE(files_ending(out_, ".tmp").empty());
    EXPECT_TRUE(f.out.empty()) << f.out;  // no result table
  }

  static fs::path suite_;
  fs::path folder_, out_;
};

fs::path BadInput::suite_;

// ---------------------------------------------------------------------------------------------
// Data

TEST_F(BadInput, MissingDataFolder) {
  const fs::path absent = folder_ / "absent";
  expect_refused(run(config_file(config_text(absent))), {"image folder " + (absent / "ref").string() + " does not exist"});
  EXPECT_FALSE(fs::exists(out_)) << "nothing may be written for a run refused on its input";
}

TEST_F(BadInput, MissingDataRootOption) {
  expect_refused(run(config_file(config_text(suite_ / "data")), {"--data-root", (folder_ / "absent").string()}),
                 {"--data-root", "Directory does not exist", (folder_ / "absent").string()}, 2);
}

TEST_F(BadInput, MissingConfigurationFile) {
  expect_refused(run(folder_ / "absent.toml"), {"--config", "File does not exist", (folder_ / "absent.toml").string()}, 2);
}

TEST_F(BadInput, UnknownQueryMode) {
  expect_refused(run(config_file(config_text(suite_ / "data")), {"--query-mode", "fast"}),
                 {"--query-mode", "fast", "exact", "mean-drive"}, 2);
}

TEST_F(BadInput, CountsOfTheOtherQueryModeAreNamedWithTheWayOut) {
  copy_trained_out();
  fs::remove(out_ / "results.json");
  expect_refused(run(suite_ / "good.toml", {"--query-mode", "mean-drive"}),
                 {(out_ / "counts").string(), "under other test-time settings", "its own --out"});
}

TEST_F(BadInput, BadCommandLineValue) {
  expect_refused(run(config_file(config_text(suite_ / "data")), {"--threads", "-1"}),
                 {"--threads", "-1", "not in range 0 to 1024"}, 2);
}

TEST_F(BadInput, CorruptImage) {
  const fs::path data = own_data(), image = data / "query" / image_name(6);
  write_text(image, std::string(3000, '\x5a'));
  expect_refused(run(config_file(config_text(data))), {image.string(), "is not an image OpenCV can decode"});
}

TEST_F(BadInput, TruncatedJpegImage) {
  const fs::path data = own_data(), image = data / "ref" / image_name(3);
  const std::string bytes = read_text(image);
  write_text(image, bytes.substr(0, bytes.size() / 2));
  expect_refused(run(config_file(config_text(data))), {"JPEG image " + image.string(), "is truncated or corrupt"});
}

TEST_F(BadInput, TruncatedPngImage) {
  const fs::path data = own_data(), image = data / "ref" / image_name(2);
  const std::string bytes = read_text(kNordlandImage);  // a PNG under a .jpg name: decoded by content
  write_text(image, bytes.substr(0, bytes.size() - 20));
  expect_refused(run(config_file(config_text(data))), {"PNG image " + image.string(), "is truncated or corrupt"});
}

TEST_F(BadInput, ImageThatIsAFolder) {
  const fs::path data = own_data();
  fs::create_directories(data / "not-an-image.jpg");
  write_text(data / "ref.txt", "ref/0000000.jpg\nnot-an-image.jpg\n");
  const std::string text = replaced(config_text(data), R"(reference = { folder = "ref", pattern = "*.jpg" })",
                                    R"(reference = { list = "ref.txt" })");
  expect_refused(run(config_file(text)), {"image list " + (data / "ref.txt").string(), "line 2",
                                          (data / "not-an-image.jpg").string(), "is not a regular file"});
}

TEST_F(BadInput, UnreadableImage) {
  if (::geteuid() == 0) GTEST_SKIP() << "file permissions do not stop root from reading";
  const fs::path data = own_data(), image = data / "query" / image_name(1);
  ::chmod(image.c_str(), 0);
  expect_refused(run(config_file(config_text(data))), {"image file " + image.string(), "cannot be opened for reading"});
}

TEST_F(BadInput, ImagesOfMixedSizes) {
  const fs::path data = own_data(), image = data / "ref" / image_name(5);
  fs::copy_file(kNordlandImage, image, fs::copy_options::overwrite_existing);  // 64x32 among 160x120
  expect_refused(run(config_file(config_text(data))),
                 {"image " + image.string() + " is 64x32 pixels", (data / "ref" / image_name(0)).string(),
                  "must share one size"});
}

TEST_F(BadInput, EmptyPlaceSet) {
  const fs::path data = own_data();
  const std::string text = replaced(config_text(data), R"(query = { folder = "query", pattern = "*.jpg" })",
                                    R"(query = { folder = "query", pattern = "*.png" })");
  expect_refused(run(config_file(text)), {"image folder " + (data / "query").string(), "holds no file matching '*.png'"});
}

TEST_F(BadInput, EmptyImageList) {
  const fs::path data = own_data();
  write_text(data / "query.txt", "# no image yet\n\n");
  const std::string text = replaced(config_text(data), R"(query = { folder = "query", pattern = "*.jpg" })",
                                    R"(query = { list = "query.txt" })");
  expect_refused(run(config_file(text)), {"image list " + (data / "query.txt").string(), "names no image"});
}

TEST_F(BadInput, NoPlaceCommonToTheTraverses) {
  const fs::path data = own_data();
  for (int place = 0; place < kPlaces; ++place)
    fs::rename(data / "query" / image_name(place), data / "query" / fmt::format("q{:07d}.jpg", place));
  expect_refused(run(config_file(config_text(data))), {"have no file name in common"});
}

TEST_F(BadInput, FrameFilterThatKeepsNothing) {
  const fs::path data = own_data();
  write_text(data / "filter.txt", "images-00001.png\n");
  const std::string text = replaced(config_text(data), "[places]", "frame_filter = \"filter.txt\"\n[places]");
  expect_refused(run(config_file(text)), {"frame filter " + (data / "filter.txt").string()});
}

TEST_F(BadInput, FewerPlacesThanTheProtocolNeeds) {
  const std::string text = replaced(config_text(suite_ / "data"), "test = [4, 10]", "test = [4, 40]");
  expect_refused(run(config_file(text)), {"cfg.toml", "places end at 40", "holds 12 common places"});
}

TEST_F(BadInput, ListNamingAMissingFile) {
  const fs::path data = own_data();
  write_text(data / "query.txt", "# query traverse\nquery/0000000.jpg\nquery/0000999.jpg\n");
  const std::string text = replaced(config_text(data), R"(query = { folder = "query", pattern = "*.jpg" })",
                                    R"(query = { list = "query.txt" })");
  expect_refused(run(config_file(text)), {"image list " + (data / "query.txt").string(), "line 3",
                                          (data / "query" / "0000999.jpg").string(), "does not exist"});
}

// ---------------------------------------------------------------------------------------------
// Ground truth

TEST_F(BadInput, GroundTruthFileOfTheWrongShape) {
  write_text(folder_ / "truth.csv", "1,0\n0,1\n");
  const std::string text =
      replaced(config_text(suite_ / "data"), "tolerance = 1", "file = \"" + (folder_ / "truth.csv").string() + "\"");
  expect_refused(run(config_file(text)), {"ground truth file '" + (folder_ / "truth.csv").string() + "'",
                                          "holds 2 x 2, expected 12 x 12 (queries x places)"});
  EXPECT_FALSE(fs::exists(out_ / "experts")) << "the ground truth is checked before any training";
}

TEST_F(BadInput, GroundTruthFileWithAValueOtherThanZeroOrOne) {
  std::string csv;
  for (int q = 0; q < kPlaces; ++q)
    for (int p = 0; p < kPlaces; ++p) csv += std::string(q == 7 && p == 3 ? "2" : q == p ? "1" : "0") + (p + 1 < kPlaces ? "," : "\n");
  write_text(folder_ / "truth.csv", csv);
  const std::string text =
      replaced(config_text(suite_ / "data"), "tolerance = 1", "file = \"" + (folder_ / "truth.csv").string() + "\"");
  expect_refused(run(config_file(text)), {(folder_ / "truth.csv").string(), "row 8, column 4 holds '2', expected 0 or 1"});
}

TEST_F(BadInput, MissingGroundTruthFile) {
  const std::string text =
      replaced(config_text(suite_ / "data"), "tolerance = 1", "file = \"" + (folder_ / "absent.csv").string() + "\"");
  expect_refused(run(config_file(text)), {"cannot open ground truth file '" + (folder_ / "absent.csv").string() + "'"});
}

// ---------------------------------------------------------------------------------------------
// Configuration

TEST_F(BadInput, ConfigurationWithAnUnknownField) {
  const std::string text = replaced(config_text(suite_ / "data"), "epochs = 2", "epoch = 2");
  expect_refused(run(config_file(text)), {"cfg.toml", "unknown field 'training.epoch'", "expected one of"});
}

TEST_F(BadInput, ConfigurationWithAMistypedField) {
  const std::string text = replaced(config_text(suite_ / "data"), "epochs = 2", "epochs = \"two\"");
  expect_refused(run(config_file(text)), {"cfg.toml", "field 'training.epochs' is \"two\", expected an integer"});
}

TEST_F(BadInput, ConfigurationWithAnOutOfRangeField) {
  const std::string text = replaced(config_text(suite_ / "data"), "excitatory = 12", "excitatory = 12\ndt_ms = 20");
  expect_refused(run(config_file(text)), {"cfg.toml", "field 'network.dt_ms' is 20, expected a value in (0, 10]"});
}

TEST_F(BadInput, ConfigurationWithOverlappingBlocks) {
  const std::string text = replaced(config_text(suite_ / "data"), "test = [4, 10]", "test = [2, 10]");
  expect_refused(run(config_file(text)), {"cfg.toml", "places.calibration [0, 4) and places.test [2, 10) overlap"});
}

TEST_F(BadInput, ConfigurationWithASyntaxError) {
  const std::string text = replaced(config_text(suite_ / "data"), "seed = 5", "seed = = 5");
  expect_refused(run(config_file(text)), {(folder_ / "cfg.toml").string() + ":2:"});
}

TEST_F(BadInput, ConfigurationInJsonWithAnError) {
  expect_refused(run(config_file(R"({"protocol": "p", "seed": -4})", "cfg.json")),
                 {"cfg.json", "field 'seed' is -4, expected a non-negative integer"});
}

// ---------------------------------------------------------------------------------------------
// Model and record files

TEST_F(BadInput, TruncatedModelFile) {
  copy_trained_out();
  const fs::path file = out_ / "experts" / "expert-0001.nsx";
  const std::string bytes = read_text(file);
  write_text(file, bytes.substr(0, bytes.size() - 100));
  expect_refused(run(suite_ / "good.toml"), {"trained expert file " + file.string(), "is truncated"});
}

TEST_F(BadInput, CorruptedModelFile) {
  copy_trained_out();
  const fs::path file = out_ / "experts" / "expert-0002.nsx";
  std::string bytes = read_text(file);
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0x04);
  write_text(file, bytes);
  expect_refused(run(suite_ / "good.toml"), {file.string(), "is corrupted: its checksum does not match"});
}

TEST_F(BadInput, ModelFileOfAnotherFormatVersion) {
  copy_trained_out();
  const fs::path file = out_ / "experts" / "expert-0000.nsx";
  std::string bytes = read_text(file);
  const std::uint32_t version = 7;  // a well-formed file with its checksum right: only the version differs
  std::memcpy(bytes.data() + 12, &version, 4);
  const std::uint32_t crc = reference_crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  write_text(file, bytes);
  expect_refused(run(suite_ / "good.toml"), {file.string(), "has format version 7; this build reads version 1"});
}

TEST_F(BadInput, FileThatIsNotAModel) {
  copy_trained_out();
  const fs::path file = out_ / "experts" / "expert-0003.nsx";
  fs::copy_file(suite_ / "good.toml", file, fs::copy_options::overwrite_existing);
  expect_refused(run(suite_ / "good.toml"), {file.string(), "is not a neuroshard model file"});
}

TEST_F(BadInput, ModelOfAnotherConfiguration) {
  copy_trained_out();
  const fs::path config = config_file(replaced(config_text(suite_ / "data"), "epochs = 2", "epochs = 3"));
  expect_refused(run(config), {(out_ / "experts" / "expert-0000.nsx").string(), "was trained with configuration hash",
                               "does not match this configuration"});
}

TEST_F(BadInput, ModelOfAnotherSeed) {
  copy_trained_out();
  const fs::path config = config_file(replaced(config_text(suite_ / "data"), "seed = 5", "seed = 6"));
  expect_refused(run(config), {(out_ / "experts" / "expert-0000.nsx").string(),
                               "holds expert 0 of places 0..2 with seed 5; the configuration expects expert 0 of "
                               "places 0..2 with seed 6"});
}

TEST_F(BadInput, CorruptedRecordFile) {
  copy_trained_out();
  const fs::path file = out_ / "counts" / "record-0001.nsc";
  std::string bytes = read_text(file);
  bytes[bytes.size() - 10] = static_cast<char>(bytes[bytes.size() - 10] ^ 0x01);
  write_text(file, bytes);
  expect_refused(run(suite_ / "good.toml"), {"spike counts file " + file.string(), "is corrupted"});
}

TEST_F(BadInput, RecordFileOfOtherImages) {
  copy_trained_out();
  // The query counts of expert 2 where the record counts of expert 3 belong.
  const fs::path file = out_ / "counts" / "record-0003.nsc";
  fs::copy_file(out_ / "counts" / "query-0002.nsc", file, fs::copy_options::overwrite_existing);
  expect_refused(run(suite_ / "good.toml"),
                 {file.string(), "was recorded from other images or another expert, or under other test-time settings"});
}

TEST_F(BadInput, EvaluateBeforeCalibrate) {
  copy_trained_out();
  fs::remove(out_ / "calibration.json");
  expect_refused(run(suite_ / "good.toml", {}, "evaluate"),
                 {"evaluate needs " + (out_ / "calibration.json").string(), "run the earlier stage first"});
}

TEST_F(BadInput, ModelMissingForALaterStage) {
  copy_trained_out();
  fs::remove(out_ / "experts" / "expert-0001.nsx");
  expect_refused(run(suite_ / "good.toml", {}, "calibrate"),
                 {"expert 1 is missing (" + (out_ / "experts" / "expert-0001.nsx").string() + ")",
                  "run the train stage first"});
}

}  // namespace
}  // namespace neuroshard::testing
