// The whole place-recognition pipeline on a few Corridor places with tiny experts: every file
// appears, the results parse, a second run resumes from the files without retraining and gives
// the same numbers, a lost expert is retrained alone, files that do not fit the configuration are
// refused, a ground-truth file gives the numbers of the tolerance it encodes, and a failed run
// leaves no results behind. Every result entry says what it is (kind, input, regularised,
// sequence length, recommended); SAD is reported per reference traverse, as the best over them
// and with sequence matching; a grid of uniform thetas is calibrated with theta_h and the
// evaluate stage refuses a calibration.json without one of its thetas.
#include "neuroshard/ensemble/pipeline.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/metrics.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/result_file.hpp"
#include "neuroshard/ensemble/sad.hpp"
#include "neuroshard/ensemble/traverse.hpp"

namespace neuroshard::ensemble {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kData = NEUROSHARD_SHARED_DATA;

// Calibration places 0..3 (experts 0: 0..2, 1: 3), test places 4..9 (experts 2: 4..6, 3: 7..9).
std::string config_text(const std::string& extra_training = "", const std::string& ground_truth = "tolerance = 1") {
  return R"(protocol = "corridor-tiny"
seed = 5
threads = 1
[data]
root = ")" + kData + R"("
reference = { folder = "corridor/ref", pattern = "*.jpg" }
query = { folder = "corridor/query", pattern = "*.jpg" }
[places]
calibration = [0, 4]
test = [4, 10]
block_size = 3
[ground_truth]
)" + ground_truth + R"(
[network]
excitatory = 12
[training]
epochs = 2
assignment_epochs = 1
initial_rest_ms = 50
)" + extra_training + R"(
[regularisation]
theta_h_grid = [0, 2, 4]
[evaluation]
sequence_lengths = [2]
single_snn = true
)";
}

ProtocolConfig tiny_config(const std::string& extra_training = "", const std::string& ground_truth = "tolerance = 1") {
  return parse_protocol_config(config_text(extra_training, ground_truth), "toml", "tiny.toml", "/");
}

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// results.json without what differs from run to run (the wall-clock seconds, and so the checksum).
json result_numbers(const fs::path& out) {
  json document = json::parse(read(out / "results.json"));
  for (json& entry : document.at("results")) entry.erase("stage_seconds");
  document.erase("checksum");  // covers the seconds too
  return document;
}

// The results.json entry of a method, by name (a failure and an empty object when there is none).
const json& entry_named(const json& results, const std::string& method) {
  static const json kNone = json::object();
  for (const json& entry : results)
    if (entry.at("method") == method) return entry;
  ADD_FAILURE() << "no result entry '" << method << "'";
  return kNone;
}

std::vector<std::string> methods_of(const json& results) {
  std::vector<std::string> methods;
  for (const json& entry : results) methods.push_back(entry.at("method").get<std::string>());
  return methods;
}

// The fields that say what an entry is: kind, input, regularised, sequence_length, recommended.
struct EntryKind {
  std::string kind, input;
  bool regularised = false;
  int sequence_length = 1;
  bool recommended = false;
  friend bool operator==(const EntryKind&, const EntryKind&) = default;
  friend std::ostream& operator<<(std::ostream& out, const EntryKind& k) {
    return out << k.kind << ", " << k.input << ", regularised " << k.regularised << ", L=" << k.sequence_length
               << ", recommended " << k.recommended;
  }
};

EntryKind kind_of(const json& entry) {
  return {entry.at("kind").get<std::string>(), entry.at("input").get<std::string>(), entry.at("regularised").get<bool>(),
          entry.at("sequence_length").get<int>(), entry.at("recommended").get<bool>()};
}

// The regularised single-query ensemble entry.
const json& regularised_entry(const json& results) {
  static const json kNone = json::object();
  for (const json& entry : results)
    if (entry.at("kind") == "ensemble" && entry.at("regularised") == true && entry.at("sequence_length") == 1) return entry;
  ADD_FAILURE() << "no regularised ensemble entry";
  return kNone;
}

struct FileState {
  fs::file_time_type written;
  std::string bytes;
  friend bool operator==(const FileState&, const FileState&) = default;
};

std::map<std::string, FileState> files_in(const fs::path& folder) {
  std::map<std::string, FileState> state;
  for (const auto& entry : fs::directory_iterator(folder))
    state[entry.path().filename().string()] = {fs::last_write_time(entry.path()), read(entry.path())};
  return state;
}

std::vector<fs::path> temporary_files(const fs::path& folder) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.path().extension() == ".tmp") found.push_back(entry.path());
  return found;
}

class Pipeline : public ::testing::Test {
 protected:
  // One trained output folder shared by the tests of this suite (training is the slow part).
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("neuroshard-pipeline-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    VprPipeline first(tiny_config(), root_ / "first", [](const std::string& stage, std::size_t done, std::size_t total) {
      if (stage == "train") first_train_total_ = total;
    });
    first.run();
    first_theta_h_ = first.theta_h();
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A copy of the first run's output folder to change freely.
  fs::path copy_of_first(const std::string& name) const {
    const fs::path copy = root_ / name;
    fs::remove_all(copy);
    fs::copy(root_ / "first", copy, fs::copy_options::recursive);
    return copy;
  }

  static fs::path root_;
  static std::size_t first_train_total_;
  static std::uint32_t first_theta_h_;
};

fs::path Pipeline::root_;
std::size_t Pipeline::first_train_total_ = 0;
std::uint32_t Pipeline::first_theta_h_ = 0;

TEST_F(Pipeline, WritesEveryFileAndParsableResults) {
  const fs::path out = root_ / "first";
  // 2 epochs x 1 reference traverse x 10 places.
  EXPECT_EQ(first_train_total_, 20u);
  for (const char* name : {"expert-0000.nsx", "expert-0001.nsx", "expert-0002.nsx", "expert-0003.nsx", "single-snn.nsx"})
    EXPECT_TRUE(fs::exists(out / "experts" / name)) << name;
  for (int block = 0; block < 4; ++block)
    for (const char* pass : {"record", "query"})
      EXPECT_TRUE(fs::exists(out / "counts" / fmt::format("{}-{:04d}.nsc", pass, block))) << pass << block;
  for (const char* name : {"calibration.json", "diagnostics.json", "stages.json", "results.json", "results.csv",
                           "pr_curve.png", "pr_curve.svg", "recall_at_n.png", "recall_at_n.svg"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  EXPECT_TRUE(temporary_files(out).empty());

  const ExpertModel expert = load_expert(out / "experts" / "expert-0003.nsx", tiny_config().expert.training_hash());
  EXPECT_EQ(expert.block, 3u);
  EXPECT_EQ(expert.first_place, 7u);
  EXPECT_EQ(expert.places, 3u);
  EXPECT_EQ(expert.seed, 5u);

  const json document = json::parse(read(out / "results.json"));
  EXPECT_EQ(document.at("format"), "neuroshard-results");
  EXPECT_NO_THROW(check_results_file(out / "results.json"));
  const json& results = document.at("results");
  // SAD and the ensemble each alone and with the one sequence length, templates, single SNN.
  EXPECT_EQ(methods_of(results),
            (std::vector<std::string>{"sad", "sad + sequence L=2", "ensemble-snn (hyperactive kept)",
                                      "ensemble-snn (regularised)", "ensemble-snn (regularised) + sequence L=2",
                                      "ensemble templates (learned weights, no spikes)",
                                      "single-snn (one neuron per place)"}));
  ASSERT_EQ(results.size(), 7u);
  // What each entry is; nothing is recommended without [evaluation] recommended = true.
  const std::map<std::string, EntryKind> kinds{
      {"sad", {"sad", "plain", false, 1, false}},
      {"sad + sequence L=2", {"sad", "plain", false, 2, false}},
      {"ensemble-snn (hyperactive kept)", {"ensemble", "plain", false, 1, false}},
      {"ensemble-snn (regularised)", {"ensemble", "plain", true, 1, false}},
      {"ensemble-snn (regularised) + sequence L=2", {"ensemble", "plain", true, 2, false}},
      {"ensemble templates (learned weights, no spikes)", {"templates", "plain", false, 1, false}},
      {"single-snn (one neuron per place)", {"single-snn", "plain", false, 1, false}}};
  for (const auto& [method, kind] : kinds) EXPECT_EQ(kind_of(entry_named(results, method)), kind) << method;
  // A sequence entry keeps its method's tuned parameters and adds its length once.
  const json& sequence_tuned = entry_named(results, "ensemble-snn (regularised) + sequence L=2").at("tuned");
  ASSERT_EQ(sequence_tuned.size(), 2u);
  EXPECT_EQ(sequence_tuned[0], entry_named(results, "ensemble-snn (regularised)").at("tuned")[0]);
  EXPECT_EQ(sequence_tuned[1].at("name"), "sequence_length");
  EXPECT_EQ(sequence_tuned[1].at("value"), 2);
  const json decision = json::parse(read(out / "diagnostics.json")).at("decision");
  for (const char* method : {"hyperactive_kept", "regularised"}) {
    EXPECT_GE(decision.at("right_expert_chosen").at(method).get<double>(), 0.0) << method;
    EXPECT_LE(decision.at("right_expert_chosen").at(method).get<double>(), 1.0) << method;
  }
  EXPECT_LE(decision.at("answered_queries").get<std::size_t>(), 6u);
  for (const json& entry : results) {
    SCOPED_TRACE(entry.at("method").get<std::string>());
    EXPECT_EQ(entry.at("protocol"), "corridor-tiny");
    EXPECT_EQ(entry.at("queries"), 6);
    EXPECT_EQ(entry.at("places"), 6);
    EXPECT_EQ(entry.at("ground_truth"), "same place index, tolerance 1");
    EXPECT_EQ(entry.at("seed"), 5);
    const double p = entry.at("p_at_100r").get<double>();
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    EXPECT_GE(entry.at("recall_at").at("25").get<double>(), p);
    for (const char* stage : {"train", "record", "calibrate", "evaluate"}) EXPECT_TRUE(entry.at("stage_seconds").contains(stage));
  }
  const json calibration = json::parse(read(out / "calibration.json"));
  EXPECT_EQ(calibration.at("theta_h").get<std::uint32_t>(), first_theta_h_);
  EXPECT_EQ(calibration.at("curve").size(), 3u);
}

TEST_F(Pipeline, ASecondRunResumesWithoutRetrainingAndGivesTheSameNumbers) {
  const fs::path out = copy_of_first("again");
  const auto experts_before = files_in(out / "experts");
  const auto counts_before = files_in(out / "counts");
  std::size_t train_total = 99;
  VprPipeline again(tiny_config(), out, [&](const std::string& stage, std::size_t, std::size_t total) {
    if (stage == "train") train_total = total;
  });
  const json stages_before = json::parse(read(out / "stages.json"));
  again.run();
  EXPECT_EQ(train_total, 0u);  // nothing left to train
  // The resumed stages keep the time their work took, plus the time of finding it done.
  const json stages_after = json::parse(read(out / "stages.json"));
  for (const char* stage : {"train", "record"})
    EXPECT_GE(stages_after.at(stage).get<double>(), stages_before.at(stage).get<double>()) << stage;
  EXPECT_EQ(files_in(out / "experts"), experts_before);
  EXPECT_EQ(files_in(out / "counts"), counts_before);
  EXPECT_EQ(result_numbers(out), result_numbers(root_ / "first"));
  EXPECT_EQ(again.theta_h(), first_theta_h_);
}

TEST_F(Pipeline, ThetaHPerRecordedPlaceScalesTheCalibratedValueToTheTestBlock) {
  const fs::path out = copy_of_first("theta-h-transfer");
  ProtocolConfig config = tiny_config();
  config.theta_h_transfer = ProtocolConfig::ThetaHTransfer::PerRecordedPlace;
  VprPipeline scaled(config, out);
  scaled.evaluate();
  // 4 calibration places, 6 test places: theta_h x 1.5, rounded to the nearest place.
  const auto expected = static_cast<std::uint32_t>(std::llround(first_theta_h_ * 1.5));
  EXPECT_EQ(scaled.theta_h(), expected);
  EXPECT_EQ(json::parse(read(out / "diagnostics.json")).at("theta_h"), expected);
  const json results = json::parse(read(out / "results.json"));
  const json& regularised = regularised_entry(results.at("results"));
  EXPECT_NE(regularised.at("method").get<std::string>().find("theta_h per recorded place"), std::string::npos);
  EXPECT_EQ(regularised.at("tuned")[0].at("value"), expected);
  EXPECT_NE(regularised.at("tuned")[0].at("source").get<std::string>().find("scaled to the test block's 6 recorded places"),
            std::string::npos)
      << regularised.at("tuned")[0].at("source");
}

TEST_F(Pipeline, TheMeanDriveQueryModeAnswersWithTheSameTrainedExperts) {
  // A variant's own output folder, answering with the experts of the first run.
  const fs::path out = root_ / "mean-drive", experts = copy_of_first("mean-drive-source") / "experts";
  fs::remove_all(out);
  const auto experts_before = files_in(experts);
  ProtocolConfig config = tiny_config();
  config.expert.query.mode = QueryMode::MeanDrive;
  std::size_t train_total = 99;
  VprPipeline mean_drive(config, out, [&](const std::string& stage, std::size_t, std::size_t total) {
    if (stage == "train") train_total = total;
  }, experts);
  mean_drive.run();
  EXPECT_EQ(train_total, 0u);  // training does not depend on the query mode
  EXPECT_EQ(files_in(experts), experts_before);
  // Its own spike counts, keyed with the mode: the exact mode's counts refuse to serve it.
  EXPECT_NE(read(out / "counts" / "record-0002.nsc"), read(root_ / "first" / "counts" / "record-0002.nsc"));
  const json exact = result_numbers(root_ / "first"), fast = result_numbers(out);
  ASSERT_EQ(fast.at("results").size(), exact.at("results").size());
  for (const char* sad : {"sad", "sad + sequence L=2"})  // SAD: the same input
    EXPECT_EQ(entry_named(fast.at("results"), sad), entry_named(exact.at("results"), sad)) << sad;
  EXPECT_NO_THROW(check_results_file(out / "results.json"));
}

TEST_F(Pipeline, FirstSpikeFusionKeepsTheQueriesFirstSpikesAndResumesFromThem) {
  const fs::path out = copy_of_first("first-spike");
  ProtocolConfig config = tiny_config();
  config.fusion = FusionRule::FirstSpike;
  const auto record_before = files_in(out / "counts");
  VprPipeline first_spike(config, out);
  first_spike.calibrate();
  first_spike.evaluate();
  // The copied query counts lack first spikes: the queries were answered again, the record pass
  // was kept, and the same spikes came out.
  const fs::path kept = out / "counts" / "query-first-spikes-0002.nsc";
  ASSERT_TRUE(fs::exists(kept));
  EXPECT_EQ(read(out / "counts" / "query-0002.nsc"), read(root_ / "first" / "counts" / "query-0002.nsc"));
  EXPECT_EQ(files_in(out / "counts").at("record-0002.nsc"), record_before.at("record-0002.nsc"));
  const json results = json::parse(read(out / "results.json"));
  std::size_t ensemble_entries = 0;
  for (const json& entry : results.at("results")) {
    if (entry.at("kind") != "ensemble") continue;
    ++ensemble_entries;
    EXPECT_NE(entry.at("method").get<std::string>().find("first-spike fusion"), std::string::npos) << entry.at("method");
  }
  EXPECT_EQ(ensemble_entries, 3u);  // hyperactive kept, regularised, regularised + sequence L=2
  // A lost first-spike file is answered again alone, to the same file and the same numbers.
  const std::string first_spikes = read(kept);
  const json numbers = result_numbers(out);
  fs::remove(kept);
  VprPipeline(config, out).evaluate();
  EXPECT_EQ(read(kept), first_spikes);
  EXPECT_EQ(result_numbers(out), numbers);
  EXPECT_NO_THROW(check_results_file(out / "results.json"));
}

TEST_F(Pipeline, TheCalibratedInputGainTrainsItsOwnExpertsAndAddsTheGainedSad) {
  const fs::path out = root_ / "input-gain";
  fs::remove_all(out);
  ProtocolConfig config = tiny_config();
  config.expert.input_gain_rule = InputGain::Calibrated;
  // The first run's experts learned without the gain: they are refused.
  EXPECT_THROW(VprPipeline(config, out, {}, copy_of_first("input-gain-source") / "experts").run(), ModelFileError);
  fs::remove_all(out);
  VprPipeline gained(config, out);
  gained.run();
  // Learned from the calibration places' pairs, with mean 1 and not all equal.
  const std::vector<float>& gain = gained.config().expert.input_gain;
  ASSERT_EQ(gain.size(), 784u);
  double sum = 0;
  for (float g : gain) sum += g;
  EXPECT_NEAR(sum / 784.0, 1.0, 1e-5);
  EXPECT_NE(*std::min_element(gain.begin(), gain.end()), *std::max_element(gain.begin(), gain.end()));
  const json results = json::parse(read(out / "results.json")).at("results");
  EXPECT_EQ(results[0].at("method"), "sad");
  for (const char* sad : {"sad", "sad + sequence L=2"})  // the same input
    EXPECT_EQ(entry_named(result_numbers(out).at("results"), sad),
              entry_named(result_numbers(root_ / "first").at("results"), sad))
        << sad;
  // SAD on the gained images, alone and with sequences; every network entry saw the gained input.
  EXPECT_EQ(kind_of(entry_named(results, "sad (calibrated input gain)")),
            (EntryKind{"sad", "calibrated-input-gain", false, 1, false}));
  EXPECT_EQ(kind_of(entry_named(results, "sad (calibrated input gain) + sequence L=2")),
            (EntryKind{"sad", "calibrated-input-gain", false, 2, false}));
  std::size_t network_entries = 0;
  for (const json& entry : results) {
    if (entry.at("kind") == "sad") continue;
    ++network_entries;
    EXPECT_EQ(entry.at("input"), "calibrated-input-gain") << entry.at("method");
    if (entry.at("kind") == "ensemble") {
      EXPECT_NE(entry.at("method").get<std::string>().find("calibrated input gain"), std::string::npos)
          << entry.at("method");
    }
  }
  EXPECT_EQ(network_entries, 5u);  // 3 ensemble, templates, single SNN
  EXPECT_NE(read(out / "experts" / "expert-0002.nsx"), read(root_ / "first" / "experts" / "expert-0002.nsx"));
  EXPECT_NO_THROW(check_results_file(out / "results.json"));
}

TEST_F(Pipeline, ALostExpertIsRetrainedAloneToTheSameModel) {
  const fs::path out = copy_of_first("lost");
  const std::string lost = read(out / "experts" / "expert-0002.nsx");
  fs::remove(out / "experts" / "expert-0002.nsx");
  fs::remove(out / "counts" / "record-0002.nsc");
  fs::remove(out / "counts" / "query-0002.nsc");
  auto others_before = files_in(out / "experts");
  std::size_t train_total = 0;
  VprPipeline resumed(tiny_config(), out, [&](const std::string& stage, std::size_t, std::size_t total) {
    if (stage == "train") train_total = total;
  });
  resumed.run();
  EXPECT_EQ(train_total, 6u);  // 2 epochs x 3 places of expert 2
  EXPECT_EQ(read(out / "experts" / "expert-0002.nsx"), lost);  // bit for bit the same expert
  auto others_after = files_in(out / "experts");
  others_after.erase("expert-0002.nsx");
  others_before.erase("expert-0002.nsx");
  EXPECT_EQ(others_after, others_before);
  EXPECT_EQ(result_numbers(out), result_numbers(root_ / "first"));
}

TEST_F(Pipeline, ExpertsOfAnotherConfigurationAreRefusedAndNoResultsAreLeft) {
  const fs::path out = copy_of_first("other-config");
  // Another training schedule: the stored hash differs.
  try {
    VprPipeline(tiny_config("rest_ms = 120"), out).run();
    ADD_FAILURE() << "experts of another configuration were used";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find((out / "experts" / "expert-0000.nsx").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not match this configuration"), std::string::npos) << e.what();
  }
  // The run failed: the old results must not pass for its results.
  EXPECT_FALSE(fs::exists(out / "results.json"));
  EXPECT_FALSE(fs::exists(out / "diagnostics.json"));
}

TEST_F(Pipeline, CountsOfOtherImagesWithTheSameNamesAreRefused) {
  const fs::path out = copy_of_first("other-queries");
  // The reference traverse as the queries: the same file names, other pixels. The experts and
  // the record pass still fit; the recorded query counts do not.
  std::string text = config_text();
  text.replace(text.find("corridor/query"), 14, "corridor/ref");
  try {
    VprPipeline(parse_protocol_config(text, "toml", "tiny.toml", "/"), out).run();
    ADD_FAILURE() << "query counts of other images were used";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find((out / "counts").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("query-"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("other images"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "results.json"));
}

TEST_F(Pipeline, AWrongCalibrationFileIsNamedWithItsField) {
  const fs::path out = copy_of_first("bad-calibration");
  json good = json::parse(read(out / "calibration.json"));
  const auto expect_refused = [&](const json& calibration, const std::string& field, const std::string& shown) {
    std::ofstream(out / "calibration.json") << calibration.dump();
    try {
      VprPipeline(tiny_config(), out).evaluate();
      ADD_FAILURE() << "calibration accepted: " << calibration.dump();
    } catch (const DataError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find((out / "calibration.json").string()), std::string::npos) << message;
      EXPECT_NE(message.find("field '" + field + "' is " + shown), std::string::npos) << message;
    }
    EXPECT_FALSE(fs::exists(out / "results.json"));
  };
  json bad = good;
  bad["theta_h"] = -3;
  expect_refused(bad, "theta_h", "-3");
  bad = good;
  bad.erase("chosen_on");
  expect_refused(bad, "chosen_on", "missing");
  bad = good;
  bad["fusion"] = "first-spike";  // calibrated for another rule than the configuration's
  expect_refused(bad, "fusion", "\"first-spike\"");
  std::ofstream(out / "calibration.json") << good.dump();
  EXPECT_NO_THROW(VprPipeline(tiny_config(), out).evaluate());
}

TEST_F(Pipeline, ExpertsOfAnotherSeedOrOtherPlacesAreRefused) {
  const fs::path out = copy_of_first("other-seed");
  std::string text = config_text();
  text.replace(text.find("seed = 5"), 8, "seed = 6");
  try {
    VprPipeline(parse_protocol_config(text, "toml", "tiny.toml", "/"), out).train();
    ADD_FAILURE() << "experts of another seed were used";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("expert-0000.nsx holds expert 0 of places 0..2 with seed 5; the configuration "
                                         "expects expert 0 of places 0..2 with seed 6"),
              std::string::npos)
        << e.what();
  }
  text = config_text();
  text.replace(text.find("block_size = 3"), 14, "block_size = 2");
  try {
    VprPipeline(parse_protocol_config(text, "toml", "tiny.toml", "/"), out).train();
    ADD_FAILURE() << "experts of other place blocks were used";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("expects expert 0 of places 0..1"), std::string::npos) << e.what();
  }
}

TEST_F(Pipeline, ACorruptExpertIsNamedBeforeAnyWork) {
  const fs::path out = copy_of_first("corrupt");
  std::string bytes = read(out / "experts" / "expert-0001.nsx");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x40);
  std::ofstream(out / "experts" / "expert-0001.nsx", std::ios::binary | std::ios::trunc) << bytes;
  try {
    VprPipeline(tiny_config(), out).run();
    ADD_FAILURE() << "a corrupt expert was used";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("expert-0001.nsx is corrupted"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "results.json"));
}

TEST_F(Pipeline, AGroundTruthFileGivesTheNumbersOfTheToleranceItEncodes) {
  // Every place of the Corridor data: a query matches the places within 1 of its index.
  const fs::path truth = root_ / "truth.csv";
  {
    std::ofstream csv(truth);
    constexpr int kPlaces = 111;
    for (int q = 0; q < kPlaces; ++q)
      for (int p = 0; p < kPlaces; ++p) csv << (std::abs(q - p) <= 1 ? '1' : '0') << (p + 1 < kPlaces ? ',' : '\n');
  }
  const fs::path out = root_ / "truth-file";
  VprPipeline(tiny_config("", "file = \"" + truth.string() + "\""), out, {}, root_ / "first" / "experts").run();
  json with_file = result_numbers(out), with_tolerance = result_numbers(root_ / "first");
  for (json* document : {&with_file, &with_tolerance})
    for (json& entry : document->at("results")) entry.erase("ground_truth");
  EXPECT_EQ(with_file, with_tolerance);
  EXPECT_EQ(json::parse(read(out / "results.json")).at("results")[0].at("ground_truth"),
            "ground-truth file " + truth.string());
}

TEST_F(Pipeline, ScoringOtherAnswersUsesTheGroundTruthFileAsTheEvaluateStageDoes) {
  // A truth file wider than the configured tolerance: a query matches the places within 2.
  const fs::path truth = root_ / "truth-2.csv";
  {
    std::ofstream csv(truth);
    constexpr int kPlaces = 111;
    for (int q = 0; q < kPlaces; ++q)
      for (int p = 0; p < kPlaces; ++p) csv << (std::abs(q - p) <= 2 ? '1' : '0') << (p + 1 < kPlaces ? ',' : '\n');
  }
  const ProtocolConfig config = tiny_config("", "file = \"" + truth.string() + "\"");
  VprPipeline pipeline(config, root_ / "truth-file-2", {}, root_ / "first" / "experts");
  pipeline.run();
  // The float answers scored again must give the evaluate stage's regularised result.
  const VprPipeline::TestSet set = pipeline.test_set();
  std::vector<SpikeCounts> answers;
  for (const ExpertModel& expert : set.experts)
    answers.push_back(respond(config.expert, expert, set.queries, Pass::Query).counts);
  const MethodResult scored = pipeline.score("again", answers, set);
  const auto regularised = std::find_if(pipeline.results().begin(), pipeline.results().end(),
                                        [](const MethodResult& r) { return r.method == "ensemble-snn (regularised)"; });
  ASSERT_NE(regularised, pipeline.results().end());
  EXPECT_EQ(scored.ground_truth, "ground-truth file " + truth.string());
  EXPECT_EQ(scored.evaluation.correct, regularised->evaluation.correct);
  EXPECT_EQ(scored.evaluation.p_at_100r, regularised->evaluation.p_at_100r);
}

TEST_F(Pipeline, AGroundTruthFileOfTheWrongShapeIsNamedBeforeTraining) {
  const fs::path truth = root_ / "small-truth.csv";
  std::ofstream(truth) << "1,0\n0,1\n";
  const fs::path out = root_ / "wrong-truth";
  try {
    VprPipeline(tiny_config("", "file = \"" + truth.string() + "\""), out).run();
    ADD_FAILURE() << "a 2 x 2 ground truth was taken for 111 places";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(truth.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("111"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));  // nothing was written at all
}

// Two reference traverses (nordland-3season: summer and fall; winter is the query traverse) on
// the tiny configuration's places, with two sequence lengths.
std::string two_references_text() {
  std::string text = config_text();
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "'" << from << "' is not in the configuration";
    else text.replace(at, from.size(), to);
  };
  replace(R"(reference = { folder = "corridor/ref", pattern = "*.jpg" })",
          R"(reference = [{ folder = "nordland-3season/summer", pattern = "images-*.png" },
             { folder = "nordland-3season/fall", pattern = "images-*.png" }])");
  replace(R"(query = { folder = "corridor/query", pattern = "*.jpg" })",
          R"(query = { folder = "nordland-3season/winter", pattern = "images-*.png" })");
  replace("sequence_lengths = [2]", "sequence_lengths = [2, 3]");
  replace("single_snn = true", "single_snn = false");
  return text;
}

TEST_F(Pipeline, TwoReferenceTraversesGiveTheSadOfEachAndTheBestOverBoth) {
  const fs::path out = root_ / "two-references";
  fs::remove_all(out);
  std::size_t train_total = 0;
  VprPipeline(parse_protocol_config(two_references_text(), "toml", "tiny.toml", "/"), out,
              [&](const std::string& stage, std::size_t, std::size_t total) {
                if (stage == "train") train_total = total;
              })
      .run();
  EXPECT_EQ(train_total, 40u);  // 2 epochs x 2 reference traverses x 10 places
  EXPECT_NO_THROW(check_results_file(out / "results.json"));
  const json results = json::parse(read(out / "results.json")).at("results");
  const std::string best_name = "sad [best of 2 reference traverses]";
  EXPECT_EQ(methods_of(results),
            (std::vector<std::string>{"sad [reference nordland-3season/summer]", "sad [reference nordland-3season/fall]",
                                      best_name, best_name + " + sequence L=2", best_name + " + sequence L=3",
                                      "ensemble-snn (hyperactive kept)", "ensemble-snn (regularised)",
                                      "ensemble-snn (regularised) + sequence L=2",
                                      "ensemble-snn (regularised) + sequence L=3",
                                      "ensemble templates (learned weights, no spikes)"}));

  // The test block's images as the pipeline sees them: places 4..9 of the places common to the
  // three traverses, scored here against each reference traverse.
  std::vector<Traverse> traverses;
  for (const char* season : {"summer", "fall", "winter"})
    traverses.push_back(traverse_from_folder(fs::path(kData) / "nordland-3season" / season, "images-*.png"));
  traverses = common_places(traverses);
  std::vector<std::vector<PlaceImage>> images;
  for (Traverse& traverse : traverses) {
    ASSERT_GE(traverse.files.size(), 10u);
    traverse.files = std::vector<fs::path>(traverse.files.begin() + 4, traverse.files.begin() + 10);
    images.push_back(load_images(traverse, {}, 1));
  }
  const Eigen::MatrixXd summer = sad_scores(images[0], images[2], 1), fall = sad_scores(images[1], images[2], 1);
  const Eigen::MatrixXd best = summer.cwiseMax(fall);
  // A fixture where the best over both traverses is neither traverse alone.
  ASSERT_TRUE((best.array() != summer.array()).any());
  ASSERT_TRUE((best.array() != fall.array()).any());
  const GroundTruth truth = GroundTruth::index_aligned(6, 6, 1);
  const auto expect_scored_as = [&](const std::string& method, const Eigen::MatrixXd& scores, int length) {
    SCOPED_TRACE(method);
    const json& entry = entry_named(results, method);
    ASSERT_TRUE(entry.contains("p_at_100r"));
    EXPECT_EQ(kind_of(entry), (EntryKind{"sad", "plain", false, length, false}));
    const Evaluation expected = evaluate(length == 1 ? scores : sequence_scores(scores, length), truth);
    EXPECT_DOUBLE_EQ(entry.at("p_at_100r").get<double>(), expected.p_at_100r);
    EXPECT_DOUBLE_EQ(entry.at("pr_auc").get<double>(), expected.pr_auc);
    EXPECT_EQ(entry.at("ties").get<std::size_t>(), expected.ties);
    // The PR thresholds are the queries' best scores: the scores themselves, not only the ranking.
    const json& thresholds = entry.at("curves").at("precision_recall").at("threshold");
    ASSERT_EQ(thresholds.size(), expected.pr_curve.size());
    for (std::size_t i = 0; i < thresholds.size(); ++i)
      EXPECT_DOUBLE_EQ(thresholds[i].get<double>(), expected.pr_curve[i].threshold) << i;
    // A sequence entry names its length once among its tuned parameters; a single one has none.
    const json& tuned = entry.at("tuned");
    if (length == 1) {
      EXPECT_TRUE(tuned.empty()) << tuned;
    } else {
      ASSERT_EQ(tuned.size(), 1u) << tuned;
      EXPECT_EQ(tuned[0].at("name"), "sequence_length");
      EXPECT_EQ(tuned[0].at("value"), length);
    }
  };
  expect_scored_as("sad [reference nordland-3season/summer]", summer, 1);
  expect_scored_as("sad [reference nordland-3season/fall]", fall, 1);
  expect_scored_as(best_name, best, 1);
  for (const int length : {2, 3}) expect_scored_as(fmt::format("{} + sequence L={}", best_name, length), best, length);
  // The ensemble's sequence entries: theta_h and their own length, nothing of the other lengths.
  for (const int length : {2, 3}) {
    const json& entry = entry_named(results, fmt::format("ensemble-snn (regularised) + sequence L={}", length));
    EXPECT_EQ(kind_of(entry), (EntryKind{"ensemble", "plain", true, length, false}));
    ASSERT_EQ(entry.at("tuned").size(), 2u) << entry.at("tuned");
    EXPECT_EQ(entry.at("tuned")[0].at("name"), "theta_h");
    EXPECT_EQ(entry.at("tuned")[1].at("value"), length);
  }
}

// The tiny configuration with one uniform theta at test, chosen from a grid with theta_h.
std::string theta_grid_text() {
  std::string text = config_text();
  const std::string table = "[regularisation]\n";
  text.replace(text.find(table), table.size(),
               "[variants]\ntheta_at_test = \"uniform\"\ntheta_test_mv = 20\n" + table +
                   "theta_test_grid_mv = [1, 6]\n");
  return text;
}

ProtocolConfig theta_grid_config() { return parse_protocol_config(theta_grid_text(), "toml", "tiny.toml", "/"); }

TEST_F(Pipeline, AThetaGridIsCalibratedTogetherWithThetaH) {
  const fs::path out = root_ / "theta-grid";
  fs::remove_all(out);
  const fs::path experts = copy_of_first("theta-grid-source") / "experts";
  // The uniform theta is a test-time variant: the first run's experts serve it.
  VprPipeline grid(theta_grid_config(), out, {}, experts);
  grid.run();
  const json calibration = json::parse(read(out / "calibration.json"));
  ASSERT_TRUE(calibration.contains("theta_test_mv")) << calibration.dump();
  const double chosen = calibration.at("theta_test_mv").get<double>();
  EXPECT_TRUE(chosen == 1 || chosen == 6) << chosen;
  // One point per (theta, theta_h), the theta the outer loop.
  const json& curve = calibration.at("curve");
  ASSERT_EQ(curve.size(), 6u) << curve.dump();
  std::size_t i = 0;
  for (const double theta : {1.0, 6.0})
    for (const std::uint32_t theta_h : {0u, 2u, 4u}) {
      EXPECT_EQ(curve[i].at("theta_test_mv").get<double>(), theta) << i;
      EXPECT_EQ(curve[i].at("theta_h").get<std::uint32_t>(), theta_h) << i;
      ++i;
    }
  // The choice is the best calibration P@100R over both grids, the first of equals.
  std::size_t first_best = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].at("p_at_100r").get<double>() > curve[first_best].at("p_at_100r").get<double>()) first_best = k;
  EXPECT_EQ(chosen, curve[first_best].at("theta_test_mv").get<double>());
  EXPECT_EQ(calibration.at("theta_h"), curve[first_best].at("theta_h"));
  EXPECT_EQ(calibration.at("p_at_100r"), curve[first_best].at("p_at_100r"));
  EXPECT_EQ(grid.config().expert.theta_test_mv, chosen);
  // The calibration block recorded and answered with every theta, the test block answered with
  // the chosen one (and recorded with it when theta_h needs the record pass); the record stage
  // left its work to them, so every counts file names its theta.
  const std::string chosen_text = fmt::format("{:g}", chosen);
  for (const char* pass : {"record", "query"})
    for (const char* theta : {"1", "6"})
      for (int block = 0; block < 2; ++block)
        EXPECT_TRUE(fs::exists(out / "counts" / fmt::format("{}-theta-{}mv-{:04d}.nsc", pass, theta, block)))
            << pass << theta << block;
  const bool test_recorded = calibration.at("theta_h").get<std::uint32_t>() > 0;
  for (int block = 2; block < 4; ++block) {
    EXPECT_TRUE(fs::exists(out / "counts" / fmt::format("query-theta-{}mv-{:04d}.nsc", chosen_text, block))) << block;
    EXPECT_EQ(fs::exists(out / "counts" / fmt::format("record-theta-{}mv-{:04d}.nsc", chosen_text, block)), test_recorded)
        << block;
  }
  std::size_t counts_files = 0;
  for (const auto& entry : fs::directory_iterator(out / "counts")) {
    ++counts_files;
    EXPECT_NE(entry.path().filename().string().find("-theta-"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(counts_files, 8u + 2u + (test_recorded ? 2u : 0u));
  // The evaluate stage answered with the chosen theta and says so.
  EXPECT_NO_THROW(check_results_file(out / "results.json"));
  const json results = json::parse(read(out / "results.json")).at("results");
  const json& regularised = regularised_entry(results);
  EXPECT_NE(regularised.at("method").get<std::string>().find("uniform theta " + chosen_text + " mV"), std::string::npos)
      << regularised.at("method");
  bool tuned = false;
  for (const json& parameter : regularised.at("tuned"))
    if (parameter.at("name") == "theta_test_mv") {
      tuned = true;
      EXPECT_EQ(parameter.at("value").get<double>(), chosen);
    }
  EXPECT_TRUE(tuned) << regularised.at("tuned");
  // test_set() adopts it too, whatever theta_test_mv the configuration holds.
  VprPipeline fresh(theta_grid_config(), out, {}, experts);
  EXPECT_EQ(fresh.config().expert.theta_test_mv, 20.0);
  const VprPipeline::TestSet set = fresh.test_set();
  EXPECT_EQ(fresh.config().expert.theta_test_mv, chosen);
  EXPECT_EQ(set.theta_h, calibration.at("theta_h").get<std::uint32_t>());
}

TEST_F(Pipeline, AThetaGridRefusesACalibrationWithoutOneOfItsThetas) {
  const fs::path out = root_ / "theta-grid-refused";
  fs::remove_all(out);
  const fs::path experts = copy_of_first("theta-grid-refused-source") / "experts";
  VprPipeline(theta_grid_config(), out, {}, experts).run();
  const json good = json::parse(read(out / "calibration.json"));
  const auto expect_refused = [&](const json& calibration, const std::string& shown) {
    SCOPED_TRACE(calibration.dump());
    std::ofstream(out / "calibration.json") << calibration.dump();
    for (const bool test_set : {false, true}) {
      try {
        VprPipeline pipeline(theta_grid_config(), out, {}, experts);
        if (test_set) pipeline.test_set();
        else pipeline.evaluate();
        ADD_FAILURE() << "calibration accepted";
      } catch (const DataError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find((out / "calibration.json").string()), std::string::npos) << message;
        EXPECT_NE(message.find("field 'theta_test_mv' is " + shown), std::string::npos) << message;
        EXPECT_NE(message.find("theta_test_grid_mv"), std::string::npos) << message;
      }
      EXPECT_FALSE(fs::exists(out / "results.json"));
    }
  };
  json bad = good;
  bad.erase("theta_test_mv");
  expect_refused(bad, "missing");
  bad = good;
  bad["theta_test_mv"] = 7;  // not in the grid
  expect_refused(bad, "7");
  bad["theta_test_mv"] = "6";
  expect_refused(bad, "\"6\"");
  std::ofstream(out / "calibration.json") << good.dump();
  EXPECT_NO_THROW(VprPipeline(theta_grid_config(), out, {}, experts).evaluate());
  EXPECT_TRUE(fs::exists(out / "results.json"));
}

TEST_F(Pipeline, RecommendedMarksTheEnsembleEntriesOnly) {
  const fs::path out = copy_of_first("recommended");
  std::string text = config_text();
  text.replace(text.find("single_snn = true"), 17, "single_snn = true\nrecommended = true");
  const ProtocolConfig config = parse_protocol_config(text, "toml", "tiny.toml", "/");
  ASSERT_TRUE(config.recommended);
  VprPipeline(config, out).evaluate();
  const json results = json::parse(read(out / "results.json")).at("results");
  std::vector<std::string> recommended;
  for (const json& entry : results) {
    EXPECT_EQ(entry.at("recommended").get<bool>(), entry.at("kind") == "ensemble") << entry.at("method");
    if (entry.at("recommended").get<bool>()) recommended.push_back(entry.at("method").get<std::string>());
  }
  EXPECT_EQ(recommended, (std::vector<std::string>{"ensemble-snn (hyperactive kept)", "ensemble-snn (regularised)",
                                                   "ensemble-snn (regularised) + sequence L=2"}));
  for (const char* method : {"sad", "sad + sequence L=2", "ensemble templates (learned weights, no spikes)",
                             "single-snn (one neuron per place)"})
    EXPECT_FALSE(entry_named(results, method).at("recommended").get<bool>()) << method;
  // The mark changes nothing else.
  json marked = result_numbers(out), plain = result_numbers(root_ / "first");
  for (json* document : {&marked, &plain})
    for (json& entry : document->at("results")) entry.erase("recommended");
  EXPECT_EQ(marked, plain);
}

}  // namespace
}  // namespace neuroshard::ensemble
