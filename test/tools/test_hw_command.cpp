// `neuroshard hw compare` and `neuroshard hw compile` on real Corridor places, as a user runs
// them: the files they write, what those files hold, resuming from kept answers, the same
// answers for any thread count, and one-line errors for bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "neuroshard/ensemble/result_file.hpp"
#include "program.hpp"

namespace neuroshard::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Two test experts of 80 neurons, 5 epochs: the whole protocol in about a second.
std::string config_text() { return CorridorConfig{.protocol = "hardware", .seed = 4}.text(); }

class HwCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("neuroshard-hw-" + std::to_string(::getpid()));
    fs::remove_all(suite_);
    fs::create_directories(suite_);
    std::ofstream(config()) << config_text();
    compared_ = run_program(compare_arguments(out(), "2"), suite_ / "logs-compare");
  }
  static void TearDownTestSuite() { fs::remove_all(suite_); }

  static fs::path config() { return suite_ / "hardware.toml"; }
  static fs::path out() { return suite_ / "run"; }
  static std::vector<std::string> compare_arguments(const fs::path& folder, const std::string& threads) {
    return {"hw",       "compare", "--config",         config().string(), "--out", folder.string(), "--threads",
            threads,    "--energy-queries", "3", "--with-current", "--no-progress"};
  }

  static fs::path suite_;
  static Finished compared_;
};

fs::path HwCommand::suite_;
Finished HwCommand::compared_;

TEST_F(HwCommand, CompareWritesTheFloatAndFixedResultsSideBySide) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  // results_fixed.json is a results file like results.json: versioned, checksummed, one entry per model.
  const auto results = ensemble::check_results_file(out() / "results_fixed.json");
  // ... with the same numbers as a CSV row and the curves as pictures, beside those of vpr.
  for (const char* file : {"results_fixed.csv", "pr_curve_fixed.png", "pr_curve_fixed.svg", "recall_at_n_fixed.png",
                           "recall_at_n_fixed.svg"})
    EXPECT_GT(fs::file_size(out() / file), 0u) << file;
  EXPECT_NE(read_text(out() / "results_fixed.csv").find("ensemble-snn-fixed-current"), std::string::npos);
  std::vector<std::string> methods;
  for (const auto& entry : results.at("results")) methods.push_back(entry.at("method"));
  EXPECT_EQ(methods, (std::vector<std::string>{"ensemble-snn-float-conductance", "ensemble-snn-float-current",
                                               "ensemble-snn-fixed-current"}));
  for (const auto& entry : results.at("results")) {
    EXPECT_EQ(entry.at("queries"), 8);
    EXPECT_GE(entry.at("p_at_100r").get<double>(), 0.0);
    EXPECT_LE(entry.at("p_at_100r").get<double>(), 1.0);
  }

  const json comparison = json::parse(read_text(out() / "hardware_comparison.json"));
  EXPECT_EQ(comparison.at("experts"), 2);
  EXPECT_EQ(comparison.at("queries"), 8);
  EXPECT_EQ(comparison.at("profile"), "loihi1");
  // The float ensemble's theta_h, from its calibration, masks both models.
  const json calibration = json::parse(read_text(out() / "calibration.json"));
  EXPECT_EQ(comparison.at("theta_h"), calibration.at("theta_h"));
  EXPECT_NE(compared_.out.find("theta_h = " + calibration.at("theta_h").dump() + " "), std::string::npos) << compared_.out;
  EXPECT_GE(comparison.at("cores").get<int>(), 2);  // at least one core per expert
  EXPECT_GE(comparison.at("chips").get<int>(), 1);
  const json& backends = comparison.at("backends");
  ASSERT_EQ(backends.size(), 3u);
  EXPECT_EQ(backends[0].at("prediction_agreement"), 1.0);  // the reference agrees with itself
  for (const json& b : backends) {
    EXPECT_GE(b.at("prediction_agreement").get<double>(), 0.0);
    EXPECT_LE(b.at("prediction_agreement").get<double>(), 1.0);
    EXPECT_GT(b.at("spikes_per_query").get<double>(), 0.0);
  }
  // Energy is priced from counted operations of the fixed-point run: dynamic and static both there.
  const json& energy = comparison.at("energy");
  EXPECT_EQ(energy.at("queries_priced"), 3);
  EXPECT_GT(energy.at("dynamic_energy_per_query_j").get<double>(), 0.0);
  EXPECT_GT(energy.at("total_energy_per_query_j").get<double>(), energy.at("dynamic_energy_per_query_j").get<double>());

  EXPECT_TRUE(fs::exists(out() / "hardware_comparison.txt"));
  EXPECT_TRUE(fs::exists(out() / "hardware" / "hardware_report.json"));
  EXPECT_NE(compared_.out.find("ensemble-snn-fixed-current"), std::string::npos) << compared_.out;
  EXPECT_NE(compared_.out.find("uJ"), std::string::npos) << compared_.out;
  // Each backend's answers of each expert are kept for resuming.
  for (const char* backend : {"float_conductance", "float_current", "fixed_current"})
    for (int block : {1, 2}) EXPECT_TRUE(fs::exists(out() / "counts" / ("hw-" + std::string(backend) + "-000" + std::to_string(block) + ".nsc")));
}

TEST_F(HwCommand, RunAgainReusesTheKeptAnswersAndAgrees) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const fs::path kept = out() / "counts" / "hw-fixed_current-0001.nsc";
  const auto written = fs::last_write_time(kept);
  const json before = results_without_timings(out() / "results_fixed.json");
  const Finished again = run_program(compare_arguments(out(), "2"), suite_ / "logs-again");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(fs::last_write_time(kept), written) << "the kept answers were computed again";
  EXPECT_EQ(results_without_timings(out() / "results_fixed.json"), before);
}

TEST_F(HwCommand, TheSameAnswersForOneThreadAsForTwo) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const json two = results_without_timings(out() / "results_fixed.json");
  const std::string two_comparison = read_text(out() / "hardware_comparison.json");
  for (const auto& entry : fs::directory_iterator(out() / "counts"))
    if (entry.path().filename().string().starts_with("hw-")) fs::remove(entry.path());
  const Finished one = run_program(compare_arguments(out(), "1"), suite_ / "logs-one-thread");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(results_without_timings(out() / "results_fixed.json"), two);
  EXPECT_EQ(read_text(out() / "hardware_comparison.json"), two_comparison);
}

TEST_F(HwCommand, TheNoiseFloorAddsTheFloatModelOnAnotherDrawAndChangesNoOtherRow) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const fs::path folder = suite_ / "noise-floor";
  fs::remove_all(folder);
  fs::copy(out(), folder, fs::copy_options::recursive);
  std::vector<std::string> arguments = compare_arguments(folder, "2");
  arguments.push_back("--noise-floor");
  const Finished f = run_program(arguments, suite_ / "logs-noise-floor");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const json with = results_without_timings(folder / "results_fixed.json");
  const json without = results_without_timings(out() / "results_fixed.json");
  ASSERT_EQ(with.at("results").size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(with.at("results")[i], without.at("results")[i]);
  EXPECT_EQ(with.at("results")[3].at("method"), "ensemble-snn-float-conductance (another input draw)");
  const json backends = json::parse(read_text(folder / "hardware_comparison.json")).at("backends");
  EXPECT_EQ(backends[3].at("backend"), "float_conductance");
  EXPECT_EQ(backends[3].at("input_draw"), 1);
  EXPECT_EQ(backends[0].at("input_draw"), 0);
  // Another draw of the input spikes gives other spike counts.
  for (const char* block : {"0001", "0002"}) {
    const fs::path first = folder / "counts" / (std::string("hw-float_conductance-") + block + ".nsc");
    const fs::path second = folder / "counts" / (std::string("hw-float_conductance-draw1-") + block + ".nsc");
    ASSERT_TRUE(fs::exists(second)) << second;
    EXPECT_NE(read_text(first), read_text(second)) << block;
  }
}

TEST_F(HwCommand, ProgrammableNeuronsAddTheConductanceProgramAndPriceIt) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  EXPECT_EQ(json::parse(read_text(out() / "hardware_comparison.json")).at("energy").at("model"), "fixed_current");
  const fs::path folder = suite_ / "loihi2";
  fs::remove_all(folder);
  fs::copy(out(), folder, fs::copy_options::recursive);
  std::vector<std::string> arguments = compare_arguments(folder, "2");
  arguments.insert(arguments.end(), {"--profile", "loihi2"});
  const Finished f = run_program(arguments, suite_ / "logs-loihi2");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto results = ensemble::check_results_file(folder / "results_fixed.json");
  std::vector<std::string> methods;
  for (const auto& entry : results.at("results")) methods.push_back(entry.at("method"));
  EXPECT_EQ(methods, (std::vector<std::string>{"ensemble-snn-float-conductance", "ensemble-snn-float-current",
                                               "ensemble-snn-fixed-current", "ensemble-snn-fixed-conductance"}));
  // The float reference does not depend on the chip: its kept answers serve here too, unchanged.
  EXPECT_EQ(results.at("results")[0], ensemble::check_results_file(out() / "results_fixed.json").at("results")[0]);
  const json comparison = json::parse(read_text(folder / "hardware_comparison.json"));
  EXPECT_EQ(comparison.at("profile"), "loihi2");
  EXPECT_EQ(comparison.at("backends")[3].at("backend"), "fixed_conductance");
  EXPECT_GT(comparison.at("backends")[3].at("spikes_per_query").get<double>(), 0.0);
  EXPECT_EQ(comparison.at("energy").at("model"), "fixed_conductance");
  EXPECT_GT(comparison.at("energy").at("dynamic_energy_per_query_j").get<double>(), 0.0);
  for (int block : {1, 2})
    EXPECT_TRUE(fs::exists(folder / "counts" / ("hw-fixed_conductance-000" + std::to_string(block) + ".nsc")));
  const json report = json::parse(read_text(folder / "hardware" / "hardware_report.json"));
  EXPECT_EQ(report.at("experts")[0].at("conductance_quantisation").at("populations")[0].at("substeps"), 2);
}

TEST_F(HwCommand, TheConductanceProgramAloneLeavesOutTheMappedForm) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const fs::path folder = suite_ / "loihi2-program";
  fs::remove_all(folder);
  fs::copy(out(), folder, fs::copy_options::recursive);
  const fs::path kept = folder / "counts" / "hw-fixed_current-0001.nsc";  // Loihi 1's, copied with the run
  ASSERT_TRUE(fs::exists(kept));
  const auto kept_time = fs::last_write_time(kept);
  std::vector<std::string> arguments = compare_arguments(folder, "2");
  arguments.insert(arguments.end(), {"--profile", "loihi2", "--no-mapped-current"});
  const Finished f = run_program(arguments, suite_ / "logs-loihi2-program");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto results = ensemble::check_results_file(folder / "results_fixed.json");
  std::vector<std::string> methods;
  for (const auto& entry : results.at("results")) methods.push_back(entry.at("method"));
  EXPECT_EQ(methods, (std::vector<std::string>{"ensemble-snn-float-conductance", "ensemble-snn-float-current",
                                               "ensemble-snn-fixed-conductance"}));
  EXPECT_EQ(fs::last_write_time(kept), kept_time) << "no fixed current answers were computed for Loihi 2";

  std::vector<std::string> loihi1 = compare_arguments(suite_ / "never-program", "2");
  loihi1.push_back("--no-mapped-current");
  const Finished refused = run_program(loihi1, suite_ / "logs-loihi1-program");
  EXPECT_EQ(refused.exit_code, 1);
  ASSERT_EQ(refused.message_lines().size(), 1u) << refused.err;
  EXPECT_NE(refused.message_lines()[0].find("--no-mapped-current leaves profile 'loihi1' no fixed-point form"),
            std::string::npos)
      << refused.err;
}

// The profile of the suite's run as a file, with one change.
fs::path profile_file(const fs::path& run, const fs::path& file, const std::string& section, const std::string& field,
                      const json& value) {
  json profile = json::parse(read_text(run / "hardware" / "hardware_report.json")).at("profile");
  profile.at(section).at(field) = value;
  std::ofstream(file) << profile.dump(2);
  return file;
}

TEST_F(HwCommand, AProfileFileOfTheSameNameButOtherLimitsAnswersAgain) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const fs::path folder = suite_ / "same-name";
  fs::remove_all(folder);
  fs::copy(out(), folder, fs::copy_options::recursive);
  const fs::path fixed = folder / "counts" / "hw-fixed_current-0001.nsc";
  const fs::path reference = folder / "counts" / "hw-float_conductance-0001.nsc";
  const auto fixed_written = fs::last_write_time(fixed), reference_written = fs::last_write_time(reference);
  // Still named loihi1, but a core has one output axon fewer.
  std::vector<std::string> arguments = compare_arguments(folder, "2");
  const fs::path profile = profile_file(out(), suite_ / "loihi1-narrower.json", "core", "output_axons", 4095);
  arguments.insert(arguments.end(), {"--profile", profile.string()});
  const Finished f = run_program(arguments, suite_ / "logs-same-name");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_NE(fs::last_write_time(fixed), fixed_written) << "answers kept for another profile were reused";
  EXPECT_EQ(fs::last_write_time(reference), reference_written) << "the float reference does not depend on the chip";
}

TEST_F(HwCommand, AFailedCompareLeavesNoEarlierResults) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const fs::path folder = suite_ / "failed";
  fs::remove_all(folder);
  fs::copy(out(), folder, fs::copy_options::recursive);
  ASSERT_TRUE(fs::exists(folder / "results_fixed.json"));
  // The excitatory cores receive two synapse groups: compiling for this profile fails.
  std::vector<std::string> arguments = compare_arguments(folder, "2");
  const fs::path profile = profile_file(out(), suite_ / "loihi1-one-group.json", "core", "synapse_configurations", 1);
  arguments.insert(arguments.end(), {"--profile", profile.string()});
  const Finished f = run_program(arguments, suite_ / "logs-failed");
  EXPECT_EQ(f.exit_code, 1) << f.err;
  ASSERT_EQ(f.message_lines().size(), 1u) << f.err;
  EXPECT_NE(f.message_lines()[0].find("synapse configurations"), std::string::npos) << f.err;
  for (const char* file : {"results_fixed.json", "hardware_comparison.json", "hardware_comparison.txt"})
    EXPECT_FALSE(fs::exists(folder / file)) << file << " of the earlier run is left";
}

TEST_F(HwCommand, OutOfRangeCommandLineValuesAreNamed) {
  // A negative count would wrap to a huge unsigned one; weights wider than Loihi's 8-bit mantissas
  // cannot be stored.
  for (const auto& [option, value, expected] :
       {std::tuple<std::string, std::string, std::string>{"--energy-queries", "-5", "not in range 0 to"},
        {"--weight-bits", "9", "not in range 1 to 8"}}) {
    const Finished f = run_program({"hw", "compare", "--config", config().string(), "--out",
                                    (suite_ / "never-range").string(), "--no-progress", option, value},
                                   suite_ / "logs-range");
    EXPECT_EQ(f.exit_code, 2) << f.err;
    ASSERT_FALSE(f.message_lines().empty()) << f.err;
    EXPECT_NE(f.message_lines()[0].find(option), std::string::npos) << f.err;
    EXPECT_NE(f.message_lines()[0].find(value), std::string::npos) << f.err;
    EXPECT_NE(f.message_lines()[0].find(expected), std::string::npos) << f.err;
  }
  EXPECT_FALSE(fs::exists(suite_ / "never-range" / "results_fixed.json"));
}

TEST_F(HwCommand, CompileWritesTheHardwareReportOfEveryTrainedExpert) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  const fs::path report_folder = suite_ / "compiled";
  const Finished compiled = run_program({"hw", "compile", "--model", (out() / "experts").string(), "--config",
                                         config().string(), "--profile", "loihi2", "--out", report_folder.string()},
                                        suite_ / "logs-compile");
  ASSERT_EQ(compiled.exit_code, 0) << compiled.err;
  const json report = json::parse(read_text(report_folder / "hardware_report.json"));
  EXPECT_EQ(report.at("experts").size(), 3u);  // the calibration expert and the two test experts
  EXPECT_EQ(report.at("profile").at("name"), "loihi2");
  EXPECT_FALSE(report.at("allocation").at("cores").empty());
  EXPECT_TRUE(fs::exists(report_folder / "hardware_report.txt"));
  EXPECT_NE(compiled.out.find("loihi2"), std::string::npos) << compiled.out;
}

TEST_F(HwCommand, CompileOfAFolderWithoutExpertsSaysSoInOneLine) {
  const fs::path empty = suite_ / "no-experts";
  fs::create_directories(empty);
  const Finished f = run_program({"hw", "compile", "--model", empty.string(), "--config", config().string(), "--out",
                                  (suite_ / "never").string()},
                                 suite_ / "logs-empty");
  EXPECT_EQ(f.exit_code, 1);
  ASSERT_EQ(f.message_lines().size(), 1u) << f.err;
  EXPECT_NE(f.message_lines()[0].find(empty.string()), std::string::npos) << f.err;
  EXPECT_NE(f.message_lines()[0].find("no trained expert"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(suite_ / "never" / "hardware_report.json"));
}

TEST_F(HwCommand, AnUnknownProfileIsNamed) {
  const Finished f = run_program({"hw", "compile", "--model", (out() / "experts").string(), "--config",
                                  config().string(), "--profile", "loihi9", "--out", (suite_ / "never").string()},
                                 suite_ / "logs-profile");
  EXPECT_EQ(f.exit_code, 1);
  ASSERT_EQ(f.message_lines().size(), 1u) << f.err;
  EXPECT_NE(f.message_lines()[0].find("loihi9"), std::string::npos) << f.err;
}

TEST_F(HwCommand, ExpertsOfAnotherConfigurationAreRefused) {
  ASSERT_EQ(compared_.exit_code, 0) << compared_.err;
  std::string other = config_text();
  other.replace(other.find("epochs = 5"), 10, "epochs = 6");
  std::ofstream(suite_ / "other.toml") << other;
  const Finished f = run_program({"hw", "compile", "--model", (out() / "experts").string(), "--config",
                                  (suite_ / "other.toml").string(), "--out", (suite_ / "never").string()},
                                 suite_ / "logs-other");
  EXPECT_EQ(f.exit_code, 1);
  ASSERT_EQ(f.message_lines().size(), 1u) << f.err;
  EXPECT_NE(f.message_lines()[0].find("expert-0000.nsx"), std::string::npos) << f.err;
}

TEST_F(HwCommand, TheMeanDriveQueryModeIsRefusedInOneLine) {
  std::ofstream(suite_ / "mean-drive.toml") << config_text() << "[variants]\nquery_mode = \"mean-drive\"\n";
  const Finished f = run_program({"hw", "compare", "--config", (suite_ / "mean-drive.toml").string(), "--out",
                                  (suite_ / "never").string(), "--no-progress"},
                                 suite_ / "logs-mean-drive");
  EXPECT_EQ(f.exit_code, 1);
  ASSERT_EQ(f.message_lines().size(), 1u) << f.err;
  EXPECT_NE(f.message_lines()[0].find("variants.query_mode is 'mean-drive'"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(suite_ / "never" / "results_fixed.json"));
}

TEST_F(HwCommand, FirstSpikeFusionIsRefusedInOneLine) {
  std::string text = config_text();
  const std::string table = "[regularisation]\n";
  text.replace(text.find(table), table.size(), table + "fusion = \"first-spike\"\n");
  std::ofstream(suite_ / "first-spike.toml") << text;
  const Finished f = run_program({"hw", "compare", "--config", (suite_ / "first-spike.toml").string(), "--out",
                                  (suite_ / "never").string(), "--no-progress"},
                                 suite_ / "logs-first-spike");
  EXPECT_EQ(f.exit_code, 1);
  ASSERT_EQ(f.message_lines().size(), 1u) << f.err;
  EXPECT_NE(f.message_lines()[0].find("regularisation.fusion is 'first-spike'"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(suite_ / "never" / "results_fixed.json"));
}

}  // namespace
}  // namespace neuroshard::testing
