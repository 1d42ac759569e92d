// Result files: JSON round trip, CSV rows, pictures that decode, atomic writes.
#include "neuroshard/ensemble/report.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "../support/scratch_folder.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"

namespace neuroshard::ensemble {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

std::size_t count_of(const std::string& text, const std::string& pattern) {
  std::size_t count = 0;
  for (auto at = text.find(pattern); at != std::string::npos; at = text.find(pattern, at + 1)) ++count;
  return count;
}

// Fields of one CSV line (RFC 4180 quotes).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// Element nesting of an XML text is balanced (every opened element is closed, in order).
bool xml_elements_balanced(const std::string& xml, std::size_t& elements) {
  std::vector<std::string> open;
  elements = 0;
  for (auto at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    const auto end = xml.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(at + 1, end - at - 1);
    if (tag.starts_with('?') || tag.starts_with('!')) continue;
    if (tag.starts_with('/')) {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
      continue;
    }
    ++elements;
    if (tag.ends_with('/')) continue;
    open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
  }
  return open.empty();
}

// Two methods evaluated on hand-made matrices (see test_metrics.cpp for the worked numbers of
// the first one: P@100R 0.4, R@5 0.6, AUC 1/3, R@100P 0.2, 2 ties, 1 silent query).
std::vector<MethodResult> example_results() {
  Eigen::MatrixXd first(5, 6);
  first << 0.9, 0.1, 0.2, 0.0, 0.3, 0.0,  //
      0.5, 0.4, 0.5, 0.1, 0.0, 0.0,       //
      0.2, 0.3, 0.6, 0.6, 0.1, 0.0,       //
      0.7, 0.1, 0.1, 0.1, 0.2, 0.8,       //
      0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  const GroundTruth truth = GroundTruth::index_aligned(5, 6, 0);
  MethodResult snn;
  snn.protocol = "nordland-sw";
  snn.method = "ensemble-snn";
  snn.ground_truth = "same place index, tolerance 0";
  snn.evaluation = evaluate(first, truth, {false, false, false, false, true});
  snn.tuned = {{"theta_h", 20, "calibration block places 0..499, best P@100R"}};
  snn.seed = 42;
  snn.stage_seconds = {{"train", 12.5}, {"query", 1.25}};
  snn.software_version = "0.1.0";

  MethodResult sad;
  sad.protocol = "nordland-sw";
  sad.method = "sad, \"patch 7\"";  // needs CSV quoting
  sad.ground_truth = "same place index, tolerance 0";
  sad.evaluation = evaluate(Eigen::MatrixXd::Identity(5, 6), truth);
  sad.seed = 0;
  sad.stage_seconds = {{"query", 0.5}, {"preprocess", 0.25}};
  sad.software_version = "0.1.0";
  return {snn, sad};
}

class Report : public ::testing::Test {
 protected:
  test_support::ScratchFolder scratch_{"report"};
  const std::filesystem::path folder_ = scratch_.path() / "report";  // not there yet: write_report makes it
};

TEST_F(Report, WritesEveryFileAndNoTemporaryOnes) {
  write_report(folder_, example_results());
  for (const char* name : {"results.json", "results.csv", "pr_curve.png", "pr_curve.svg", "recall_at_n.png", "recall_at_n.svg"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(folder_ / name)) << name;
    EXPECT_FALSE(std::filesystem::exists(temporary_path_for(folder_ / name))) << name;
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder_)) ++files;
  EXPECT_EQ(files, 6u);
}

TEST_F(Report, ASuffixedReportSitsBesideThePlainOneAndIsRemovedAlone) {
  write_report(folder_, example_results());
  write_report(folder_, example_results(), "_fixed");
  for (const char* name : {"results_fixed.json", "results_fixed.csv", "pr_curve_fixed.png", "pr_curve_fixed.svg",
                           "recall_at_n_fixed.png", "recall_at_n_fixed.svg"})
    EXPECT_TRUE(std::filesystem::is_regular_file(folder_ / name)) << name;
  EXPECT_EQ(read_text(folder_ / "results_fixed.json"), read_text(folder_ / "results.json"));
  remove_report(folder_, "_fixed");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder_)) ++files;
  EXPECT_EQ(files, 6u);  // the plain report, untouched
  EXPECT_TRUE(std::filesystem::is_regular_file(folder_ / "results.json"));
}

TEST_F(Report, ResultsJsonRoundTrip) {
  const std::vector<MethodResult> results = example_results();
  write_report(folder_, results);
  const auto document = nlohmann::json::parse(read_text(folder_ / "results.json"));
  EXPECT_EQ(document.at("format"), "neuroshard-results");
  EXPECT_EQ(document.at("format_version"), 1);
  ASSERT_EQ(document.at("results").size(), 2u);
  const auto& snn = document.at("results").at(0);
  EXPECT_EQ(snn.at("protocol"), "nordland-sw");
  EXPECT_EQ(snn.at("method"), "ensemble-snn");
  EXPECT_EQ(snn.at("ground_truth"), "same place index, tolerance 0");
  EXPECT_EQ(snn.at("queries"), 5);
  EXPECT_EQ(snn.at("places"), 6);
  EXPECT_EQ(snn.at("silent_queries"), 1);
  EXPECT_DOUBLE_EQ(snn.at("p_at_100r").get<double>(), 0.4);
  const auto& recall_at = snn.at("recall_at");
  ASSERT_EQ(recall_at.size(), 6u);
  EXPECT_DOUBLE_EQ(recall_at.at("1").get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(recall_at.at("5").get<double>(), 0.6);
  for (const char* n : {"10", "15", "20", "25"}) EXPECT_DOUBLE_EQ(recall_at.at(n).get<double>(), 0.8) << n;
  EXPECT_DOUBLE_EQ(snn.at("pr_auc").get<double>(), results[0].evaluation.pr_auc);
  EXPECT_NEAR(snn.at("pr_auc").get<double>(), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(snn.at("pr_auc_rule"), kPrAucRule);
  EXPECT_DOUBLE_EQ(snn.at("recall_at_100p").get<double>(), 0.2);
  EXPECT_EQ(snn.at("ties"), 2);
  ASSERT_EQ(snn.at("tuned").size(), 1u);
  EXPECT_EQ(snn.at("tuned").at(0).at("name"), "theta_h");
  EXPECT_EQ(snn.at("tuned").at(0).at("value"), 20);
  EXPECT_EQ(snn.at("tuned").at(0).at("source"), "calibration block places 0..499, best P@100R");
  EXPECT_EQ(snn.at("seed"), 42);
  EXPECT_DOUBLE_EQ(snn.at("stage_seconds").at("train").get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(snn.at("stage_seconds").at("query").get<double>(), 1.25);
  EXPECT_EQ(snn.at("software_version"), "0.1.0");
  const auto& pr = snn.at("curves").at("precision_recall");
  for (const char* column : {"threshold", "precision", "recall"}) ASSERT_EQ(pr.at(column).size(), 5u) << column;
  EXPECT_DOUBLE_EQ(pr.at("threshold").at(0).get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(pr.at("precision").at(2).get<double>(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(pr.at("recall").at(2).get<double>(), 0.4);
  EXPECT_TRUE(pr.at("threshold").at(4).is_null());  // the silent queries' -infinity
  EXPECT_DOUBLE_EQ(pr.at("precision").at(4).get<double>(), 0.4);
  EXPECT_EQ(snn.at("curves").at("recall_at_n").size(), static_cast<std::size_t>(kMaxRecallN));
  const auto& sad = document.at("results").at(1);
  EXPECT_EQ(sad.at("method"), "sad, \"patch 7\"");
  EXPECT_DOUBLE_EQ(sad.at("p_at_100r").get<double>(), 1.0);
  EXPECT_TRUE(sad.at("tuned").empty());
}

TEST_F(Report, CsvHasOneRowPerMethodAndAlignedColumns) {
  write_report(folder_, example_results());
  std::istringstream csv(read_text(folder_ / "results.csv"));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(csv_fields(line));
  ASSERT_EQ(rows.size(), 3u);
  const auto& header = rows[0];
  for (const auto& row : rows) EXPECT_EQ(row.size(), header.size());
  const auto column = [&](const std::string& name) {
    const auto found = std::find(header.begin(), header.end(), name);
    EXPECT_NE(found, header.end()) << name;
    return static_cast<std::size_t>(found - header.begin());
  };
  EXPECT_EQ(rows[1][column("method")], "ensemble-snn");
  EXPECT_EQ(rows[2][column("method")], "sad, \"patch 7\"");
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("p_at_100r")]), 0.4);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("recall_at_5")]), 0.6);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("recall_at_100p")]), 0.2);
  EXPECT_EQ(rows[1][column("ties")], "2");
  EXPECT_EQ(rows[1][column("tuned")], "theta_h=20 (calibration block places 0..499, best P@100R)");
  // Stage columns are the union, in order of first appearance; missing stages stay empty.
  EXPECT_EQ(header.back(), "seconds_preprocess");
  EXPECT_EQ(rows[1][column("seconds_train")], "12.5");
  EXPECT_EQ(rows[2][column("seconds_train")], "");
  EXPECT_EQ(rows[2][column("seconds_preprocess")], "0.25");
}

// What an entry is, for the programs that read the files: kind, input, regularised,
// sequence_length and recommended, as given, in results.json and results.csv alike.
std::vector<MethodResult> described_results() {
  std::vector<MethodResult> results = example_results();
  results[0].kind = "ensemble";
  results[0].input = "calibrated-input-gain";
  results[0].regularised = true;
  results[0].sequence_length = 4;
  results[0].recommended = true;
  results[1].kind = "sad";
  results[1].input = "plain";
  results[1].regularised = false;
  results[1].sequence_length = 1;
  results[1].recommended = false;
  MethodResult templates = example_results()[1];
  templates.method = "ensemble templates";
  templates.kind = "templates";
  templates.input = "on, off";  // needs CSV quoting
  templates.sequence_length = 10;
  results.push_back(templates);
  return results;
}

TEST(MethodResultDefaults, AreASingleQueryOfThePlainEnsemble) {
  const MethodResult result;
  EXPECT_EQ(result.kind, "ensemble");
  EXPECT_EQ(result.input, "plain");
  EXPECT_FALSE(result.regularised);
  EXPECT_EQ(result.sequence_length, 1);
  EXPECT_FALSE(result.recommended);
}

TEST_F(Report, ResultsJsonCarriesWhatEachEntryIs) {
  write_report(folder_, described_results());
  const auto document = nlohmann::ordered_json::parse(read_text(folder_ / "results.json"));  // in the file's order
  const auto& results = document.at("results");
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0].at("kind"), "ensemble");
  EXPECT_EQ(results[0].at("input"), "calibrated-input-gain");
  EXPECT_EQ(results[0].at("regularised"), true);
  EXPECT_EQ(results[0].at("sequence_length"), 4);
  EXPECT_EQ(results[0].at("recommended"), true);
  EXPECT_EQ(results[1].at("kind"), "sad");
  EXPECT_EQ(results[1].at("input"), "plain");
  EXPECT_EQ(results[1].at("regularised"), false);
  EXPECT_EQ(results[1].at("sequence_length"), 1);
  EXPECT_EQ(results[1].at("recommended"), false);
  EXPECT_EQ(results[2].at("kind"), "templates");
  EXPECT_EQ(results[2].at("input"), "on, off");
  EXPECT_EQ(results[2].at("sequence_length"), 10);
  // Booleans and an integer, not strings.
  EXPECT_TRUE(results[0].at("regularised").is_boolean());
  EXPECT_TRUE(results[0].at("recommended").is_boolean());
  EXPECT_TRUE(results[0].at("sequence_length").is_number_integer());
  // They follow the method, before the numbers.
  std::vector<std::string> keys;
  for (const auto& [key, value] : results[0].items()) keys.push_back(key);
  ASSERT_GE(keys.size(), 8u);
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 8),
            (std::vector<std::string>{"protocol", "method", "kind", "input", "regularised", "sequence_length",
                                      "recommended", "ground_truth"}));
}

TEST_F(Report, ResultsCsvCarriesWhatEachEntryIs) {
  write_report(folder_, described_results());
  std::istringstream csv(read_text(folder_ / "results.csv"));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(csv_fields(line));
  ASSERT_EQ(rows.size(), 4u);
  const auto& header = rows[0];
  for (const auto& row : rows) EXPECT_EQ(row.size(), header.size());
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 7),
            (std::vector<std::string>{"protocol", "method", "kind", "input", "regularised", "sequence_length",
                                      "recommended"}));
  const auto column = [&](const std::string& name) {
    const auto found = std::find(header.begin(), header.end(), name);
    EXPECT_NE(found, header.end()) << name;
    return static_cast<std::size_t>(found - header.begin());
  };
  const std::vector<std::vector<std::string>> expected{{"ensemble", "calibrated-input-gain", "true", "4", "true"},
                                                       {"sad", "plain", "false", "1", "false"},
                                                       {"templates", "on, off", "false", "10", "false"}};
  for (std::size_t r = 0; r < expected.size(); ++r) {
    SCOPED_TRACE(r);
    const auto& row = rows[r + 1];
    EXPECT_EQ(row[column("kind")], expected[r][0]);
    EXPECT_EQ(row[column("input")], expected[r][1]);
    EXPECT_EQ(row[column("regularised")], expected[r][2]);
    EXPECT_EQ(row[column("sequence_length")], expected[r][3]);
    EXPECT_EQ(row[column("recommended")], expected[r][4]);
  }
  EXPECT_EQ(rows[3][column("method")], "ensemble templates");
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("p_at_100r")]), 0.4);  // the numbers stay in their columns
}

TEST_F(Report, PicturesDecodeAndSvgHasOnePolylinePerMethod) {
  const std::vector<MethodResult> results = example_results();
  write_report(folder_, results);
  for (const char* name : {"pr_curve.png", "recall_at_n.png"}) {
    const cv::Mat image = cv::imread((folder_ / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.cols, 900) << name;
    EXPECT_EQ(image.rows, 560) << name;
    // Curves are drawn in colour: some pixel is neither white, black nor grey.
    std::size_t coloured = 0;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        const auto pixel = image.at<cv::Vec3b>(y, x);
        coloured += (pixel[0] != pixel[1] || pixel[1] != pixel[2]) ? 1 : 0;
      }
    }
    EXPECT_GT(coloured, 200u) << name;
  }
  for (const char* name : {"pr_curve.svg", "recall_at_n.svg"}) {
    const std::string svg = read_text(folder_ / name);
    EXPECT_TRUE(svg.starts_with("<?xml")) << name;
    EXPECT_EQ(count_of(svg, "<svg "), 1u) << name;
    EXPECT_EQ(count_of(svg, "<polyline "), results.size()) << name;
    std::size_t elements = 0;
    EXPECT_TRUE(xml_elements_balanced(svg, elements)) << name;
    EXPECT_GT(elements, 20u) << name;
    EXPECT_NE(svg.find("sad, &quot;patch 7&quot;"), std::string::npos) << name;  // legend text, escaped
  }
  // The recall curve has one point per N; the PR curve of the first method its five points.
  const std::string recall_svg = read_text(folder_ / "recall_at_n.svg");
  const auto polyline = recall_svg.find("<polyline ");
  const auto points = recall_svg.substr(polyline, recall_svg.find('>', polyline) - polyline);
  EXPECT_EQ(count_of(points, ","), static_cast<std::size_t>(kMaxRecallN));
  const std::string pr_svg = read_text(folder_ / "pr_curve.svg");
  const auto pr_polyline = pr_svg.find("<polyline ");
  EXPECT_EQ(count_of(pr_svg.substr(pr_polyline, pr_svg.find('>', pr_polyline) - pr_polyline), ","), 5u);
}

TEST(ComparisonTable, ListsEveryMethodInPercent) {
  const std::string table = comparison_table(example_results());
  std::istringstream lines(table);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);  // header, rule, two methods
  EXPECT_NE(rows[0].find("P@100R"), std::string::npos);
  EXPECT_NE(rows[0].find("AUC"), std::string::npos);
  EXPECT_EQ(rows[1].find_first_not_of('-'), std::string::npos);
  // ensemble-snn: P@100R 40.0, R@5 60.0, R@10 80.0, R@25 80.0, AUC 33.3, R@100P 20.0, 2 ties, 1 silent.
  EXPECT_TRUE(rows[2].starts_with("nordland-sw  ensemble-snn")) << rows[2];
  for (const char* value : {"40.0", "60.0", "80.0", "33.3", "20.0"}) EXPECT_NE(rows[2].find(value), std::string::npos) << value;
  EXPECT_TRUE(rows[2].ends_with("2       1")) << rows[2];
  EXPECT_NE(rows[3].find("100.0"), std::string::npos);
}

TEST(ReportInput, RejectsAnEvaluationWithoutRecallCurve) {
  MethodResult empty;
  empty.method = "unevaluated";
  const std::vector<MethodResult> results{empty};
  EXPECT_THROW(results_to_json(results), ParameterError);
  EXPECT_THROW(comparison_table(results), ParameterError);
}

TEST_F(Report, AtomicWriteReplacesContentAndLeavesNoTemporary) {
  std::filesystem::create_directories(folder_);
  const auto path = folder_ / "model.bin";
  write_file_atomically(path, std::string_view("first"));
  EXPECT_EQ(read_text(path), "first");
  const std::vector<std::uint8_t> bytes{0, 1, 2, 255};
  write_file_atomically(path, bytes);
  const std::string written = read_text(path);
  EXPECT_EQ(std::vector<std::uint8_t>(written.begin(), written.end()), bytes);
  EXPECT_FALSE(std::filesystem::exists(temporary_path_for(path)));
  EXPECT_EQ(temporary_path_for(path).filename(), "model.bin.tmp");
}

TEST_F(Report, AtomicWriteFailureNamesThePathAndKeepsTheTarget) {
  const auto missing = folder_ / "no_such_folder" / "results.json";
  try {
    write_file_atomically(missing, std::string_view("x"));
    FAIL() << "wrote into a missing folder";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos) << error.what();
  }
  // Renaming onto a folder fails after the temporary file was written: the folder stays and the
  // temporary file is removed.
  const auto folder_target = folder_ / "occupied";
  std::filesystem::create_directories(folder_target / "inner");
  EXPECT_THROW(write_file_atomically(folder_target, std::string_view("x")), Error);
  EXPECT_TRUE(std::filesystem::is_directory(folder_target / "inner"));
  EXPECT_FALSE(std::filesystem::exists(temporary_path_for(folder_target)));
}

}  // namespace
}  // namespace neuroshard::ensemble
