// Protocol configurations: every field read and validated, every mistake a user can make answered
// by a ConfigError that names the file and the field, in TOML and JSON alike; the shipped
// configurations load.
#include "../support/scratch_folder.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace neuroshard::ensemble {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigs = fs::path(NEUROSHARD_FIXTURES) / ".." / ".." / "configs";

// A complete configuration touching every table; tests replace or add lines.
const std::string kFull = R"(protocol = "corridor"
seed = 7
threads = 2

[data]
root = "data"
reference = { folder = "corridor/ref", pattern = "*.jpg" }
query = { folder = "corridor/query", pattern = "*.jpg" }

[places]
calibration = [0, 25]
test = [25, 111]
block_size = 20

[ground_truth]
tolerance = 2
also_tolerance = 0

[network]
excitatory = 50
tau_ge_ms = 2.0
tau_gi_ms = 3.0
theta_plus_mv = 0.1
tau_theta_ms = 1e6
nu_pre = 0.001
nu_post = 0.02
pre_sign = "depress"
w_exc_to_inh = 9.5
w_inh_to_exc = 16.0
dt_ms = 0.5

[training]
epochs = 4
assignment_epochs = 2
stimulus_ms = 300
rest_ms = 100
initial_rest_ms = 200
intensity = 2.0
normalisation_total = 70.0

[variants]
renormalise_after_training = true
theta_at_test = "mean"

[regularisation]
theta_h_grid = [0, 3, 9]
fusion = "inverse-activity"

[evaluation]
sequence_lengths = [2, 5]
sad = false
single_snn = true
templates = false
)";

ProtocolConfig parse(const std::string& text, const std::string& format = "toml") {
  return parse_protocol_config(text, format, "cfg." + format, "/base");
}

// Replaces the first occurrence of `from` (which must be there) by `to`.
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) ADD_FAILURE() << "'" << from << "' is not in the configuration";
  else text.replace(at, from.size(), to);
  return text;
}

// Inserts `line` right after the header line `table` ("" for the top level).
std::string with_line(const std::string& table, const std::string& line) {
  if (table.empty()) return line + "\n" + kFull;
  return edited(kFull, table + "\n", table + "\n" + line + "\n");
}

// The message of the ConfigError thrown for `text`; fails the test when it loads.
std::string error_of(const std::string& text, const std::string& format = "toml") {
  try {
    parse(text, format);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the configuration loaded:\n" << text;
  return {};
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(ProtocolConfig, ReadsEveryField) {
  const ProtocolConfig c = parse(kFull);
  EXPECT_EQ(c.protocol, "corridor");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.threads, 2u);
  EXPECT_EQ(c.data_root, fs::path("/base/data"));
  ASSERT_EQ(c.references.size(), 1u);
  EXPECT_EQ(c.references[0].folder, fs::path("corridor/ref"));
  EXPECT_EQ(c.references[0].pattern, "*.jpg");
  EXPECT_TRUE(c.references[0].list.empty());
  EXPECT_EQ(c.query.folder, fs::path("corridor/query"));
  EXPECT_FALSE(c.frame_filter.has_value());
  EXPECT_EQ(c.calibration.first, 0u);
  EXPECT_EQ(c.calibration.last, 25u);
  EXPECT_EQ(c.test.first, 25u);
  EXPECT_EQ(c.test.last, 111u);
  EXPECT_EQ(c.test.size(), 86u);
  EXPECT_EQ(c.block_size, 20u);
  EXPECT_EQ(c.tolerance, 2u);
  ASSERT_TRUE(c.also_tolerance.has_value());
  EXPECT_EQ(*c.also_tolerance, 0u);

  const ExpertConfig& e = c.expert;
  EXPECT_EQ(e.excitatory, 50u);
  EXPECT_EQ(e.exc.tau_ge_ms, 2.0);
  EXPECT_EQ(e.exc.tau_gi_ms, 3.0);
  EXPECT_EQ(e.inh.tau_ge_ms, 2.0);  // the inhibitory neurons share the synaptic time constants
  EXPECT_EQ(e.inh.tau_gi_ms, 3.0);
  EXPECT_EQ(e.exc.theta_plus_mv, 0.1);
  EXPECT_EQ(e.exc.tau_theta_ms, 1e6);
  EXPECT_EQ(e.stdp.nu_pre, 0.001);
  EXPECT_EQ(e.stdp.nu_post, 0.02);
  EXPECT_EQ(e.stdp.pre_sign, models::PreTermSign::Depress);
  EXPECT_EQ(e.w_exc_to_inh, 9.5f);
  EXPECT_EQ(e.w_inh_to_exc, 16.0f);
  EXPECT_EQ(e.dt_ms, 0.5);
  EXPECT_EQ(e.epochs, 4);
  EXPECT_EQ(e.assignment_epochs, 2);
  EXPECT_EQ(e.stimulus_ms, 300.0);
  EXPECT_EQ(e.rest_ms, 100.0);
  EXPECT_EQ(e.initial_rest_ms, 200.0);
  EXPECT_EQ(e.intensity, 2.0);
  EXPECT_EQ(e.normalisation_total, 70.0);
  EXPECT_TRUE(e.renormalise_after_training);
  EXPECT_EQ(e.theta_at_test, ThetaAtTest::Mean);
  EXPECT_EQ(e.query.mode, QueryMode::Exact);  // the default
  EXPECT_EQ(c.theta_h_grid, (std::vector<std::uint32_t>{0, 3, 9}));
  EXPECT_EQ(c.fusion, FusionRule::InverseActivity);
  EXPECT_EQ(c.sequence_lengths, (std::vector<int>{2, 5}));
  EXPECT_FALSE(c.sad);
  EXPECT_TRUE(c.single_snn);
  EXPECT_FALSE(c.templates);
}

TEST(ProtocolConfig, ReadsTheMeanDriveQueryMode) {
  const ProtocolConfig c = parse(edited(kFull, "theta_at_test = \"mean\"",
                                        "query_mode = \"mean-drive\"\nquery_dt_ms = 0.25\nquery_stimulus_ms = 150"));
  EXPECT_EQ(c.expert.query.mode, QueryMode::MeanDrive);
  EXPECT_EQ(c.expert.query.dt_ms, 0.25);
  EXPECT_EQ(c.expert.query.stimulus_ms, 150.0);
  EXPECT_EQ(c.expert.theta_at_test, ThetaAtTest::Learned);
}

TEST(ProtocolConfig, ReadsTheUniformTheta) {
  const ProtocolConfig c = parse(edited(kFull, "theta_at_test = \"mean\"", "theta_at_test = \"uniform\"\ntheta_test_mv = 39.5"));
  EXPECT_EQ(c.expert.theta_at_test, ThetaAtTest::Uniform);
  EXPECT_EQ(c.expert.theta_test_mv, 39.5);
}

TEST(ProtocolConfig, ReadsTheRecommendedMethodsVariants) {
  const ProtocolConfig c = parse(
      edited(edited(edited(kFull, "theta_at_test = \"mean\"",
                           "theta_at_test = \"uniform\"\ntheta_test_mv = 30\ninput_coding = \"on-off\"\n"
                           "weights_at_test = \"standardised\""),
                    "theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = [20, 30, 45]"),
             "templates = false", "templates = false\nrecommended = true"));
  EXPECT_EQ(c.expert.input_coding, InputCoding::OnOff);
  EXPECT_EQ(c.expert.inputs, 1568u);  // an on and an off input per pixel
  EXPECT_EQ(c.expert.weights_at_test, WeightsAtTest::Standardised);
  EXPECT_EQ(c.theta_test_grid_mv, (std::vector<int>{20, 30, 45}));
  EXPECT_TRUE(c.recommended);
  // The defaults: the reference's.
  const ProtocolConfig reference = parse(kFull);
  EXPECT_EQ(reference.expert.input_coding, InputCoding::Intensity);
  EXPECT_EQ(reference.expert.inputs, 784u);
  EXPECT_EQ(reference.expert.weights_at_test, WeightsAtTest::Learned);
  EXPECT_TRUE(reference.theta_test_grid_mv.empty());
  EXPECT_FALSE(reference.recommended);
  // The same in JSON.
  const ProtocolConfig json = parse(R"({"protocol": "p", "data": {"root": "d", "reference": {"folder": "r"},
      "query": {"folder": "q"}}, "places": {"calibration": [0, 5], "test": [5, 10]},
      "variants": {"theta_at_test": "uniform", "theta_test_mv": 30, "input_coding": "on-off"},
      "regularisation": {"theta_test_grid_mv": [25]}, "evaluation": {"recommended": true}})",
                                    "json");
  EXPECT_EQ(json.expert.inputs, 1568u);
  EXPECT_EQ(json.theta_test_grid_mv, (std::vector<int>{25}));
  EXPECT_TRUE(json.recommended);
}

TEST(ProtocolConfig, AThetaTestGridNeedsTheUniformThetaAndAValue) {
  // Without theta_at_test = "uniform" (here "mean") the grid is refused, naming the field.
  const std::string without_uniform =
      error_of(edited(kFull, "theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = [30, 40]"));
  EXPECT_CONTAINS(without_uniform, "cfg.toml");
  EXPECT_CONTAINS(without_uniform, "'regularisation.theta_test_grid_mv'");
  EXPECT_CONTAINS(without_uniform, "variants.theta_at_test = \"uniform\"");
  // The learned theta (no [variants] theta_at_test at all) too.
  const std::string learned = error_of(edited(edited(kFull, "theta_at_test = \"mean\"", ""), "theta_h_grid = [0, 3, 9]",
                                              "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = [30]"));
  EXPECT_CONTAINS(learned, "'regularisation.theta_test_grid_mv'");
  // An empty grid, with the uniform theta and without it.
  for (const char* theta : {"theta_at_test = \"uniform\"\ntheta_test_mv = 30", "theta_at_test = \"mean\""}) {
    const std::string empty = error_of(edited(edited(kFull, "theta_at_test = \"mean\"", theta), "theta_h_grid = [0, 3, 9]",
                                              "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = []"));
    EXPECT_CONTAINS(empty, "cfg.toml");
    EXPECT_CONTAINS(empty, "'regularisation.theta_test_grid_mv'");
    EXPECT_CONTAINS(empty, "is empty, expected at least one value");
  }
}

TEST(ProtocolConfig, AnUnknownInputCodingIsNamedWithItsChoices) {
  const std::string message = error_of(edited(kFull, "theta_at_test = \"mean\"", "input_coding = \"retina\""));
  EXPECT_CONTAINS(message, "cfg.toml");
  EXPECT_CONTAINS(message, "'variants.input_coding'");
  EXPECT_CONTAINS(message, "is 'retina', expected 'intensity' (reference) or 'on-off'");
}

TEST(ProtocolConfig, ReadsTheInputGainRule) {
  const ProtocolConfig c = parse(edited(kFull, "theta_at_test = \"mean\"", "input_gain = \"calibrated\""));
  EXPECT_EQ(c.expert.input_gain_rule, InputGain::Calibrated);
  EXPECT_TRUE(c.expert.input_gain.empty());  // computed from the data by the pipeline
  EXPECT_EQ(parse(kFull).expert.input_gain_rule, InputGain::None);
  EXPECT_EQ(c.expert.input_gain_power, 1.0);
  const ProtocolConfig squared =
      parse(edited(kFull, "theta_at_test = \"mean\"", "input_gain = \"calibrated\"\ninput_gain_power = 2"));
  EXPECT_EQ(squared.expert.input_gain_power, 2.0);
  EXPECT_EQ(squared.expert.input_gain_max, 0.0);  // unbounded unless given
  const ProtocolConfig bounded =
      parse(edited(kFull, "theta_at_test = \"mean\"", "input_gain = \"calibrated\"\ninput_gain_max = 3"));
  EXPECT_EQ(bounded.expert.input_gain_max, 3.0);
  EXPECT_NE(bounded.expert.training_hash(), squared.expert.training_hash());
}

TEST(ProtocolConfig, ReadsTheInputDelays) {
  const ProtocolConfig c = parse(edited(kFull, "theta_at_test = \"mean\"", "input_delays = \"per-source\""));
  EXPECT_EQ(c.expert.input_delays, InputDelays::PerSource);
  EXPECT_EQ(parse(kFull).expert.input_delays, InputDelays::PerSynapse);
  // A different network: trained experts of one never load for the other.
  EXPECT_NE(c.expert.training_hash(), parse(kFull).expert.training_hash());
}

TEST(ProtocolConfig, ReadsTheRestIntegration) {
  const ProtocolConfig c = parse(edited(kFull, "theta_at_test = \"mean\"", "rest_integration = \"closed-form\""));
  EXPECT_EQ(c.expert.rest_integration, RestIntegration::ClosedForm);
  EXPECT_EQ(parse(kFull).expert.rest_integration, RestIntegration::Stepped);
  // It shapes training: experts trained with one never load for the other.
  EXPECT_NE(c.expert.training_hash(), parse(kFull).expert.training_hash());
}

TEST(ProtocolConfig, ReadsTheFirstSpikeFusionRule) {
  const ProtocolConfig c = parse(edited(kFull, "fusion = \"inverse-activity\"", "fusion = \"first-spike\""));
  EXPECT_EQ(c.fusion, FusionRule::FirstSpike);
}

TEST(ProtocolConfig, ThetaHTransfersUnchangedOrPerRecordedPlace) {
  ProtocolConfig c = parse(edited(kFull, "fusion = \"inverse-activity\"", "theta_h_transfer = \"per-recorded-place\""));
  EXPECT_EQ(c.theta_h_transfer, ProtocolConfig::ThetaHTransfer::PerRecordedPlace);
  c.calibration = {0, 500};
  c.test = {500, 2761};
  EXPECT_EQ(c.test_theta_h(10), 45u);  // 10 x 2261 / 500 = 45.2
  EXPECT_EQ(c.test_theta_h(5), 23u);   // 22.6
  EXPECT_EQ(c.test_theta_h(0), 0u);
  c.theta_h_transfer = ProtocolConfig::ThetaHTransfer::Unchanged;
  EXPECT_EQ(c.test_theta_h(10), 10u);
  EXPECT_EQ(parse(kFull).theta_h_transfer, ProtocolConfig::ThetaHTransfer::Unchanged);
}

TEST(ProtocolConfig, OptionalTablesKeepTheReferenceDefaults) {
  const ProtocolConfig c = parse(R"(protocol = "p"
[data]
reference = { folder = "r" }
query = { list = "q.txt" }
[places]
calibration = [0, 5]
test = [5, 9]
)");
  const ExpertConfig reference;
  EXPECT_EQ(c.seed, 0u);
  EXPECT_EQ(c.threads, 0u);
  EXPECT_EQ(c.data_root, fs::path("/base/."));
  EXPECT_EQ(c.references[0].pattern, "*");
  EXPECT_EQ(c.query.list, fs::path("q.txt"));
  EXPECT_TRUE(c.query.folder.empty());
  EXPECT_EQ(c.block_size, 25u);
  EXPECT_EQ(c.tolerance, 0u);
  EXPECT_FALSE(c.also_tolerance.has_value());
  EXPECT_EQ(c.expert.hash(), reference.hash());
  EXPECT_EQ(c.theta_h_grid, ProtocolConfig{}.theta_h_grid);
  EXPECT_EQ(c.fusion, FusionRule::MeanCount);
  EXPECT_EQ(c.sequence_lengths, ProtocolConfig{}.sequence_lengths);
  EXPECT_TRUE(c.sad);
  EXPECT_FALSE(c.single_snn);
  EXPECT_TRUE(c.templates);
}

TEST(ProtocolConfig, SeveralReferenceTraversesAndAFrameFilter) {
  std::string text = edited(kFull, R"(reference = { folder = "corridor/ref", pattern = "*.jpg" })",
                            R"(reference = [{ folder = "a" }, { list = "b.txt" }])");
  text = edited(text, "[places]", "frame_filter = \"filter.txt\"\n[places]");
  const ProtocolConfig c = parse(text);
  ASSERT_EQ(c.references.size(), 2u);
  EXPECT_EQ(c.references[0].folder, fs::path("a"));
  EXPECT_EQ(c.references[1].list, fs::path("b.txt"));
  ASSERT_TRUE(c.frame_filter.has_value());
  EXPECT_EQ(*c.frame_filter, fs::path("filter.txt"));
}

TEST(ProtocolConfig, DataRootAbsoluteRelativeAndOverridden) {
  EXPECT_EQ(parse(edited(kFull, R"(root = "data")", R"(root = "/elsewhere")")).data_root, fs::path("/elsewhere"));
  EXPECT_EQ(parse_protocol_config(kFull, "toml", "cfg.toml", "/base", fs::path("/override")).data_root,
            fs::path("/override"));
}

// ---------------------------------------------------------------------------------------------
// Unknown fields: a misspelt name must never be ignored, at any level.

struct UnknownField {
  std::string table;  // header line after which the stray field goes ("" for the top level)
  std::string line;
  std::string named;  // how the message names it
};

class UnknownFields : public ::testing::TestWithParam<UnknownField> {};

TEST_P(UnknownFields, AreNamedWithTheirTable) {
  const UnknownField& p = GetParam();
  const std::string message = error_of(with_line(p.table, p.line));
  EXPECT_CONTAINS(message, "cfg.toml");
  EXPECT_CONTAINS(message, "unknown field '" + p.named + "'");
  EXPECT_CONTAINS(message, "expected one of");
}

INSTANTIATE_TEST_SUITE_P(EveryTable, UnknownFields,
                         ::testing::Values(UnknownField{"", "sede = 1", "sede"},
                                           UnknownField{"[data]", "rooot = \"x\"", "data.rooot"},
                                           UnknownField{"[places]", "blocksize = 3", "places.blocksize"},
                                           UnknownField{"[ground_truth]", "tolerence = 1", "ground_truth.tolerence"},
                                           UnknownField{"[network]", "excitatroy = 3", "network.excitatroy"},
                                           UnknownField{"[training]", "epoch = 3", "training.epoch"},
                                           UnknownField{"[variants]", "theta = \"mean\"", "variants.theta"},
                                           UnknownField{"[regularisation]", "grid = [1]", "regularisation.grid"},
                                           UnknownField{"[evaluation]", "sadd = true", "evaluation.sadd"}));

TEST(ProtocolConfig, AnUnknownFieldListsTheFieldsReadOnlyWhenPresent) {
  // also_tolerance, theta_test_mv and input_gain_max are looked for, not read, when absent.
  const std::string tolerance = error_of(edited(kFull, "also_tolerance = 0", "also_tolerence = 0"));
  EXPECT_CONTAINS(tolerance, "unknown field 'ground_truth.also_tolerence'");
  EXPECT_CONTAINS(tolerance, "also_tolerance");
  const std::string variants = error_of(with_line("[variants]", "theta_test = 39"));
  EXPECT_CONTAINS(variants, "theta_test_mv");
  EXPECT_CONTAINS(variants, "input_gain_max");
}

TEST(ProtocolConfig, APresentationTooLongToRecordIsRefusedBeforeTraining) {
  // 7000 + 100 ms at 0.5 ms: 14200 steps, fine; at 0.1 ms 71000, beyond the 16-bit first-spike steps.
  EXPECT_NO_THROW(parse(edited(kFull, "stimulus_ms = 300", "stimulus_ms = 7000")));
  const std::string message = error_of(edited(edited(kFull, "stimulus_ms = 300", "stimulus_ms = 7000"), "dt_ms = 0.5",
                                              "dt_ms = 0.1"));
  EXPECT_CONTAINS(message, "cfg.toml");
  EXPECT_CONTAINS(message, "training.stimulus_ms + training.rest_ms = 7000 + 100 at network.dt_ms = 0.1");
  EXPECT_CONTAINS(message, "71000 steps, expected at most 65534");
}

TEST(ProtocolConfig, UnknownFieldInsideATraverseAndAnUnknownTable) {
  EXPECT_CONTAINS(error_of(edited(kFull, R"(pattern = "*.jpg" })", R"(pattern = "*.jpg", patern = "x" })")),
                  "unknown field 'data.reference.patern'");
  EXPECT_CONTAINS(error_of(edited(kFull, R"(query = { folder = "corridor/query", pattern = "*.jpg" })",
                                  R"(query = { folder = "q", lst = "x" })")),
                  "unknown field 'data.query.lst'");
  EXPECT_CONTAINS(error_of(kFull + "\n[traning]\nepochs = 3\n"), "unknown field 'traning'");
  EXPECT_CONTAINS(error_of(edited(kFull, R"(reference = { folder = "corridor/ref", pattern = "*.jpg" })",
                                  R"(reference = [{ folder = "a" }, { folder = "b", x = 1 }])")),
                  "unknown field 'data.reference[1].x'");
}

// ---------------------------------------------------------------------------------------------
// Wrong types.

struct Mistake {
  std::string from, to;  // the text edit that makes the configuration wrong
  std::string field;      // the field the message must name
  std::string expected;   // what the message must say was expected
};

class WrongTypes : public ::testing::TestWithParam<Mistake> {};

TEST_P(WrongTypes, NameTheFieldAndTheExpectedType) {
  const Mistake& p = GetParam();
  const std::string message = error_of(edited(kFull, p.from, p.to));
  EXPECT_CONTAINS(message, "cfg.toml");
  EXPECT_CONTAINS(message, "'" + p.field + "'");
  EXPECT_CONTAINS(message, p.expected);
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, WrongTypes,
    ::testing::Values(Mistake{"protocol = \"corridor\"", "protocol = 3", "protocol", "expected a string"},
                      Mistake{"seed = 7", "seed = \"seven\"", "seed", "expected an integer"},
                      Mistake{"seed = 7", "seed = 7.5", "seed", "expected an integer"},
                      Mistake{"threads = 2", "threads = true", "threads", "expected an integer"},
                      Mistake{"root = \"data\"", "root = [\"data\"]", "data.root", "expected a string"},
                      Mistake{"folder = \"corridor/ref\"", "folder = 12", "data.reference.folder", "expected a string"},
                      Mistake{"block_size = 20", "block_size = 2.5", "places.block_size", "expected an integer"},
                      Mistake{"tolerance = 2", "tolerance = \"2\"", "ground_truth.tolerance", "expected an integer"},
                      Mistake{"dt_ms = 0.5", "dt_ms = \"fast\"", "network.dt_ms", "expected a number"},
                      Mistake{"pre_sign = \"depress\"", "pre_sign = false", "network.pre_sign", "expected a string"},
                      Mistake{"epochs = 4", "epochs = 4.0", "training.epochs", "expected an integer"},
                      Mistake{"renormalise_after_training = true", "renormalise_after_training = 1",
                              "variants.renormalise_after_training", "expected true or false"},
                      Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = 9", "regularisation.theta_h_grid",
                              "expected a list of integers"},
                      Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, \"3\"]", "regularisation.theta_h_grid",
                              "expected integers"},
                      Mistake{"sad = false", "sad = \"no\"", "evaluation.sad", "expected true or false"},
                      Mistake{"calibration = [0, 25]", "calibration = \"0..25\"", "places.calibration",
                              "expected [first, last)"}));

TEST(ProtocolConfig, ATableGivenAsAValue) {
  EXPECT_CONTAINS(error_of(edited(kFull, R"(query = { folder = "corridor/query", pattern = "*.jpg" })",
                                  R"(query = "corridor/query")")),
                  "'data.query' must be a table");
  EXPECT_CONTAINS(error_of(R"({"protocol": "p", "data": 3})", "json"), "'data' must be a table");
}

// ---------------------------------------------------------------------------------------------
// Values out of range.

class OutOfRange : public ::testing::TestWithParam<Mistake> {};

TEST_P(OutOfRange, NameTheFieldTheValueAndTheRange) {
  const Mistake& p = GetParam();
  const std::string message = error_of(edited(kFull, p.from, p.to));
  EXPECT_CONTAINS(message, "cfg.toml");
  EXPECT_CONTAINS(message, "'" + p.field + "'");
  EXPECT_CONTAINS(message, p.expected);
}

INSTANTIATE_TEST_SUITE_P(
    EveryBound, OutOfRange,
    ::testing::Values(
        Mistake{"seed = 7", "seed = -1", "seed", "expected a non-negative integer"},
        Mistake{"protocol = \"corridor\"", "protocol = \"../elsewhere\"", "protocol",
                "is '../elsewhere', expected a name of letters, digits, '-', '_' and '.' not starting with '.'"},
        Mistake{"protocol = \"corridor\"", "protocol = \"\"", "protocol", "is '', expected a name of letters"},
        Mistake{"protocol = \"corridor\"", "protocol = \"a b\"", "protocol", "is 'a b', expected a name"},
        Mistake{"threads = 2", "threads = 5000", "threads", "is 5000, expected an integer in [0, 1024]"},
        Mistake{"block_size = 20", "block_size = 0", "places.block_size", "is 0, expected an integer in [1, "},
        Mistake{"tolerance = 2", "tolerance = -1", "ground_truth.tolerance", "is -1, expected an integer in [0, "},
        Mistake{"also_tolerance = 0", "also_tolerance = -2", "ground_truth.also_tolerance", "is -2"},
        Mistake{"excitatory = 50", "excitatory = 0", "network.excitatory", "is 0, expected an integer in [1, "},
        Mistake{"tau_ge_ms = 2.0", "tau_ge_ms = 0.0", "network.tau_ge_ms", "is 0, expected a value in (0, "},
        Mistake{"tau_gi_ms = 3.0", "tau_gi_ms = -3.0", "network.tau_gi_ms", "is -3, expected a value in (0, "},
        Mistake{"theta_plus_mv = 0.1", "theta_plus_mv = 101", "network.theta_plus_mv", "expected a value in [0, 100]"},
        Mistake{"tau_theta_ms = 1e6", "tau_theta_ms = 0", "network.tau_theta_ms", "expected a value in (0, "},
        Mistake{"nu_pre = 0.001", "nu_pre = 1.5", "network.nu_pre", "is 1.5, expected a value in [0, 1]"},
        Mistake{"nu_post = 0.02", "nu_post = -0.02", "network.nu_post", "expected a value in [0, 1]"},
        Mistake{"pre_sign = \"depress\"", "pre_sign = \"both\"", "network.pre_sign",
                "is 'both', expected 'potentiate' (reference code) or 'depress'"},
        Mistake{"w_exc_to_inh = 9.5", "w_exc_to_inh = -1", "network.w_exc_to_inh", "expected a value in [0, "},
        Mistake{"w_inh_to_exc = 16.0", "w_inh_to_exc = 1e5", "network.w_inh_to_exc", "expected a value in [0, "},
        Mistake{"dt_ms = 0.5", "dt_ms = 0", "network.dt_ms", "expected a value in (0, 10]"},
        Mistake{"dt_ms = 0.5", "dt_ms = 11", "network.dt_ms", "is 11, expected a value in (0, 10]"},
        Mistake{"dt_ms = 0.5", "dt_ms = nan", "network.dt_ms", "is \"NaN\", expected a number"},
        Mistake{"dt_ms = 0.5", "dt_ms = inf", "network.dt_ms", "is \"Infinity\", expected a number"},
        Mistake{"epochs = 4", "epochs = 0", "training.epochs", "is 0, expected an integer in [1, "},
        Mistake{"assignment_epochs = 2", "assignment_epochs = 5", "training.assignment_epochs",
                "is 5, expected at most epochs = 4"},
        Mistake{"assignment_epochs = 2", "assignment_epochs = 0", "training.assignment_epochs", "is 0"},
        Mistake{"stimulus_ms = 300", "stimulus_ms = 0", "training.stimulus_ms", "expected a value in (0, "},
        Mistake{"rest_ms = 100", "rest_ms = -1", "training.rest_ms", "expected a value in [0, "},
        Mistake{"initial_rest_ms = 200", "initial_rest_ms = -5", "training.initial_rest_ms", "expected a value in [0, "},
        Mistake{"intensity = 2.0", "intensity = 0", "training.intensity", "expected a value in (0, "},
        Mistake{"normalisation_total = 70.0", "normalisation_total = -nan", "training.normalisation_total",
                "expected a number"},
        Mistake{"theta_at_test = \"mean\"", "theta_at_test = \"median\"", "variants.theta_at_test",
                "is 'median', expected 'learned', 'mean' or 'uniform'"},
        Mistake{"theta_at_test = \"mean\"", "theta_at_test = 2", "variants.theta_at_test", "is 2, expected a string"},
        Mistake{"theta_at_test = \"mean\"", "theta_at_test = \"uniform\"", "variants.theta_test_mv",
                "is missing: theta_at_test = \"uniform\" needs the one theta (mV)"},
        Mistake{"theta_at_test = \"mean\"", "theta_at_test = \"mean\"\ntheta_test_mv = 39", "variants.theta_test_mv",
                "is only used with theta_at_test = \"uniform\""},
        Mistake{"theta_at_test = \"mean\"", "theta_at_test = \"uniform\"\ntheta_test_mv = -1", "variants.theta_test_mv",
                "is -1, expected a value in [0, 1000]"},
        Mistake{"theta_at_test = \"mean\"", "input_gain = \"learned\"", "variants.input_gain",
                "is 'learned', expected 'none' (reference) or 'calibrated'"},
        Mistake{"theta_at_test = \"mean\"", "input_gain_power = 2", "variants.input_gain_power",
                "is only used with input_gain = \"calibrated\""},
        Mistake{"theta_at_test = \"mean\"", "input_gain = \"calibrated\"\ninput_gain_power = 0",
                "variants.input_gain_power", "expected a value in (0, 4]"},
        Mistake{"theta_at_test = \"mean\"", "input_gain_max = 3", "variants.input_gain_max",
                "is only used with input_gain = \"calibrated\""},
        Mistake{"theta_at_test = \"mean\"", "input_gain = \"calibrated\"\ninput_gain_max = 0.5",
                "variants.input_gain_max", "expected a value in [1, "},
        Mistake{"theta_at_test = \"mean\"", "input_delays = \"none\"", "variants.input_delays",
                "is 'none', expected 'per-synapse' (reference) or 'per-source'"},
        Mistake{"theta_at_test = \"mean\"", "rest_integration = \"skip\"", "variants.rest_integration",
                "is 'skip', expected 'stepped' (reference) or 'closed-form'"},
        Mistake{"theta_at_test = \"mean\"", "query_mode = \"fast\"", "variants.query_mode",
                "is 'fast', expected 'exact' or 'mean-drive'"},
        Mistake{"theta_at_test = \"mean\"", "query_dt_ms = 0", "variants.query_dt_ms", "expected a value in (0, 10]"},
        Mistake{"theta_at_test = \"mean\"", "query_stimulus_ms = -5", "variants.query_stimulus_ms",
                "expected a value in (0, "},
        Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, -3]", "regularisation.theta_h_grid",
                "holds -3, expected integers in [0, "},
        Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = []", "regularisation.theta_h_grid",
                "is empty, expected at least one value"},
        Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = [30, 40]",
                "regularisation.theta_test_grid_mv", "is only used with variants.theta_at_test = \"uniform\""},
        Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = [30, 1001]",
                "regularisation.theta_test_grid_mv", "holds 1001, expected integers in [1, 1000]"},
        Mistake{"theta_h_grid = [0, 3, 9]", "theta_h_grid = [0, 3, 9]\ntheta_test_grid_mv = [30.5]",
                "regularisation.theta_test_grid_mv", "holds 30.5, expected integers"},
        Mistake{"theta_at_test = \"mean\"", "weights_at_test = \"normalised\"", "variants.weights_at_test",
                "is 'normalised', expected 'learned' (reference) or 'standardised'"},
        Mistake{"theta_at_test = \"mean\"", "input_coding = \"on_off\"", "variants.input_coding",
                "is 'on_off', expected 'intensity' (reference) or 'on-off'"},
        Mistake{"theta_at_test = \"mean\"", "input_coding = 2", "variants.input_coding", "is 2, expected a string"},
        Mistake{"templates = false", "templates = false\nrecommended = \"yes\"", "evaluation.recommended",
                "expected true or false"},
        Mistake{"fusion = \"inverse-activity\"", "fusion = \"max\"", "regularisation.fusion",
                "is 'max', expected 'mean-count' (reference), 'inverse-activity', 'per-expert-normalised' or 'first-spike'"},
        Mistake{"fusion = \"inverse-activity\"", "theta_h_transfer = \"scaled\"", "regularisation.theta_h_transfer",
                "is 'scaled', expected 'unchanged' (reference) or 'per-recorded-place'"},
        Mistake{"sequence_lengths = [2, 5]", "sequence_lengths = [0]", "evaluation.sequence_lengths",
                "holds 0, expected integers in [1, 1000]"},
        Mistake{"calibration = [0, 25]", "calibration = [5, 5]", "places.calibration",
                "is [5, 5), expected first < last"},
        Mistake{"test = [25, 111]", "test = [111, 25]", "places.test", "is [111, 25), expected first < last"},
        Mistake{"test = [25, 111]", "test = [-1, 111]", "places.test", "expected [first, last) as two non-negative"},
        Mistake{"test = [25, 111]", "test = [25]", "places.test", "expected [first, last) as two non-negative"}));

TEST(ProtocolConfig, AGroundTruthFileReplacesTheTolerance) {
  const std::string with_file = edited(kFull, "tolerance = 2\nalso_tolerance = 0", "file = \"truth.csv\"");
  const ProtocolConfig c = parse(with_file);
  ASSERT_TRUE(c.truth_file.has_value());
  EXPECT_EQ(*c.truth_file, fs::path("truth.csv"));
  EXPECT_FALSE(parse(kFull).truth_file.has_value());
  EXPECT_CONTAINS(error_of(edited(with_file, "file = \"truth.csv\"", "file = \"truth.csv\"\ntolerance = 1")),
                  "field 'ground_truth.file' excludes 'tolerance' and 'also_tolerance'");
  EXPECT_CONTAINS(error_of(edited(with_file, "file = \"truth.csv\"", "file = 3")),
                  "field 'ground_truth.file' is 3, expected a string");
}

TEST(ProtocolConfig, OverlappingCalibrationAndTestPlacesAreRefused) {
  const std::string message = error_of(edited(kFull, "test = [25, 111]", "test = [20, 111]"));
  EXPECT_CONTAINS(message, "cfg.toml");
  EXPECT_CONTAINS(message, "places.calibration [0, 25) and places.test [20, 111) overlap");
  // Adjacent blocks, and a test block before the calibration block, are fine.
  EXPECT_NO_THROW(parse(edited(edited(kFull, "test = [25, 111]", "test = [0, 25]"), "calibration = [0, 25]",
                               "calibration = [25, 40]")));
  EXPECT_CONTAINS(error_of(edited(kFull, "calibration = [0, 25]", "calibration = [30, 40]")),
                  "places.calibration [30, 40) and places.test [25, 111) overlap");
}

// ---------------------------------------------------------------------------------------------
// Missing fields.

TEST(ProtocolConfig, MissingRequiredFieldsAreNamed) {
  EXPECT_CONTAINS(error_of(edited(kFull, "protocol = \"corridor\"\n", "")), "field 'protocol' is missing");
  EXPECT_CONTAINS(error_of(edited(kFull, "[places]", "[placez]")), "field 'places' is missing");
  EXPECT_CONTAINS(error_of(R"(protocol = "p")"), "field 'data' is missing");
  EXPECT_CONTAINS(error_of(edited(kFull, "reference = { folder = \"corridor/ref\", pattern = \"*.jpg\" }\n", "")),
                  "'data.reference'");
  EXPECT_CONTAINS(error_of(edited(kFull, "query = { folder = \"corridor/query\", pattern = \"*.jpg\" }\n", "")),
                  "field 'data.query' is missing");
  EXPECT_CONTAINS(error_of(edited(kFull, "calibration = [0, 25]\n", "")), "'places.calibration'");
  EXPECT_CONTAINS(error_of(edited(kFull, "test = [25, 111]\n", "")), "'places.test'");
}

TEST(ProtocolConfig, ATraverseNeedsExactlyOneOfFolderOrList) {
  EXPECT_CONTAINS(error_of(edited(kFull, R"(folder = "corridor/ref", pattern = "*.jpg")", R"(pattern = "*.jpg")")),
                  "'data.reference' needs exactly one of 'folder' or 'list'");
  EXPECT_CONTAINS(error_of(edited(kFull, R"(folder = "corridor/query",)", R"(folder = "q", list = "q.txt",)")),
                  "'data.query' needs exactly one of 'folder' or 'list'");
  EXPECT_CONTAINS(error_of(edited(kFull, R"(reference = { folder = "corridor/ref", pattern = "*.jpg" })",
                                  "reference = []")),
                  "'data.reference' is empty, expected at least one reference traverse");
}

// ---------------------------------------------------------------------------------------------
// Syntax and formats.

TEST(ProtocolConfig, TomlSyntaxErrorNamesTheLine) {
  const std::string message = error_of(edited(kFull, "seed = 7", "seed = = 7"));
  EXPECT_CONTAINS(message, "cfg.toml:2:");
  const std::string unterminated = error_of(edited(kFull, "[training]", "[training"));
  EXPECT_CONTAINS(unterminated, "cfg.toml:");
  EXPECT_CONTAINS(unterminated, ":32:");  // the line of the broken header
  EXPECT_CONTAINS(error_of(kFull + "sad = true\n"), "cfg.toml:54:");  // a key given twice
}

TEST(ProtocolConfig, JsonReadsTheSameAsToml) {
  const std::string json = R"({"protocol": "corridor", "seed": 7, "threads": 2,
    "data": {"root": "data", "reference": {"folder": "corridor/ref", "pattern": "*.jpg"},
             "query": {"folder": "corridor/query", "pattern": "*.jpg"}},
    "places": {"calibration": [0, 25], "test": [25, 111], "block_size": 20},
    "ground_truth": {"tolerance": 2, "also_tolerance": 0},
    "network": {"excitatory": 50, "tau_ge_ms": 2.0, "tau_gi_ms": 3.0, "theta_plus_mv": 0.1, "tau_theta_ms": 1e6,
                "nu_pre": 0.001, "nu_post": 0.02, "pre_sign": "depress", "w_exc_to_inh": 9.5,
                "w_inh_to_exc": 16.0, "dt_ms": 0.5},
    "training": {"epochs": 4, "assignment_epochs": 2, "stimulus_ms": 300, "rest_ms": 100, "initial_rest_ms": 200,
                 "intensity": 2.0, "normalisation_total": 70.0},
    "variants": {"renormalise_after_training": true, "theta_at_test": "mean"},
    "regularisation": {"theta_h_grid": [0, 3, 9], "fusion": "inverse-activity"},
    "evaluation": {"sequence_lengths": [2, 5], "sad": false, "single_snn": true, "templates": false}})";
  const ProtocolConfig from_json = parse(json, "json"), from_toml = parse(kFull);
  EXPECT_EQ(from_json.expert.hash(), from_toml.expert.hash());
  EXPECT_EQ(from_json.protocol, from_toml.protocol);
  EXPECT_EQ(from_json.seed, from_toml.seed);
  EXPECT_EQ(from_json.data_root, from_toml.data_root);
  EXPECT_EQ(from_json.calibration.last, from_toml.calibration.last);
  EXPECT_EQ(from_json.test.first, from_toml.test.first);
  EXPECT_EQ(from_json.block_size, from_toml.block_size);
  EXPECT_EQ(from_json.theta_h_grid, from_toml.theta_h_grid);
  EXPECT_EQ(from_json.sequence_lengths, from_toml.sequence_lengths);
  EXPECT_EQ(from_json.fusion, from_toml.fusion);
  EXPECT_EQ(from_json.sad, from_toml.sad);

  EXPECT_CONTAINS(error_of(edited(json, "\"seed\": 7", "\"seed\": 7, \"sead\": 1"), "json"),
                  "cfg.json: unknown field 'sead'");
  EXPECT_CONTAINS(error_of(edited(json, "\"epochs\": 4", "\"epochs\": 4.5"), "json"),
                  "field 'training.epochs' is 4.5, expected an integer");
  EXPECT_CONTAINS(error_of(edited(json, "\"seed\": 7,", "\"seed\": 7"), "json"), "cfg.json: not valid JSON");
  EXPECT_CONTAINS(error_of("[1, 2]", "json"), "cfg.json: '(top level)' must be a table");
  // Beyond int64 (TOML refuses it in its parser, JSON does not): as written, not wrapped to -1.
  EXPECT_CONTAINS(error_of(edited(json, "\"threads\": 2", "\"threads\": 18446744073709551615"), "json"),
                  "field 'threads' is 18446744073709551615, expected an integer in [0, 1024]");
  // A number beyond the range of a double is refused as invalid JSON, not let through as another error.
  EXPECT_CONTAINS(error_of(R"({"protocol": "p", "seed": 3333E33333})", "json"), "cfg.json: not valid JSON");
}

TEST(ProtocolConfig, UnknownFormatIsRefused) {
  EXPECT_CONTAINS(error_of(kFull, "yaml"), "unknown configuration format 'yaml', expected .toml or .json");
}

class ConfigFile : public ::testing::Test {
 protected:
  test_support::ScratchFolder scratch_{"config"};
  const fs::path folder_ = scratch_.path();
};

TEST_F(ConfigFile, LoadsByExtensionAndResolvesTheRootBesideTheFile) {
  std::ofstream(folder_ / "p.toml") << kFull;
  const ProtocolConfig c = load_protocol_config(folder_ / "p.toml");
  EXPECT_EQ(c.file, folder_ / "p.toml");
  EXPECT_EQ(c.data_root, folder_ / "data");
}

TEST_F(ConfigFile, MissingFileAndUnknownExtensionAreNamed) {
  try {
    load_protocol_config(folder_ / "absent.toml");
    ADD_FAILURE() << "a missing file loaded";
  } catch (const ConfigError& e) {
    EXPECT_CONTAINS(e.what(), "cannot read configuration file " + (folder_ / "absent.toml").string());
  }
  std::ofstream(folder_ / "p.yaml") << kFull;
  try {
    load_protocol_config(folder_ / "p.yaml");
    ADD_FAILURE() << "a .yaml file loaded";
  } catch (const ConfigError& e) {
    EXPECT_CONTAINS(e.what(), (folder_ / "p.yaml").string());
    EXPECT_CONTAINS(e.what(), "unknown configuration format '.yaml'");
  }
}

TEST(ShippedConfigs, AllLoad) {
  std::size_t loaded = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kConfigs)) {  // configs/variants/ too
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const ProtocolConfig c = load_protocol_config(entry.path());
    EXPECT_FALSE(c.protocol.empty());
    EXPECT_GT(c.test.size(), 0u);
    EXPECT_TRUE(fs::exists(c.data_root)) << c.data_root;
    ++loaded;
  }
  EXPECT_GE(loaded, 15u);
}

// configs/recommended/: one file per protocol, the same method in each (only the protocol, the
// seed, the data, the places and the ground truth differ), marked as the recommended method.
TEST(ShippedConfigs, RecommendedConfigsShareOneMethod) {
  std::vector<ProtocolConfig> configs;
  for (const auto& entry : fs::directory_iterator(kConfigs / "recommended"))
    if (entry.path().extension() == ".toml") configs.push_back(load_protocol_config(entry.path()));
  ASSERT_GE(configs.size(), 5u);
  for (const ProtocolConfig& c : configs) {
    SCOPED_TRACE(c.file.string());
    EXPECT_TRUE(c.recommended);
    EXPECT_EQ(c.expert.hash(), configs.front().expert.hash());
    EXPECT_EQ(c.theta_h_grid, configs.front().theta_h_grid);
    EXPECT_EQ(c.theta_test_grid_mv, configs.front().theta_test_grid_mv);
    EXPECT_FALSE(c.theta_test_grid_mv.empty()) << "the uniform theta is chosen by the calibrate stage";
    EXPECT_EQ(c.fusion, configs.front().fusion);
    EXPECT_EQ(c.theta_h_transfer, configs.front().theta_h_transfer);
    EXPECT_EQ(c.sequence_lengths, configs.front().sequence_lengths);
    EXPECT_EQ(c.sad, configs.front().sad);
    EXPECT_EQ(c.templates, configs.front().templates);
    EXPECT_EQ(c.single_snn, configs.front().single_snn);
  }
}

}  // namespace
}  // namespace neuroshard::ensemble
