#include "neuroshard/ensemble/protocol_config.hpp"

#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/responses.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace neuroshard::ensemble {

namespace {

using nlohmann::json;

// Reads one table of the configuration, remembering which keys were used so that any other key
// is reported as unknown (a misspelt field must not be silently ignored).
class Table {
 public:
  Table(const json& node, std::string path, const std::string& origin)
      : node_(node), path_(std::move(path)), origin_(origin) {
    if (!node_.is_object()) fail("must be a table");
  }

  template <class T>
  std::optional<T> optional(const std::string& key) {
    used_.insert(key);
    if (!node_.contains(key)) return std::nullopt;
    return convert<T>(node_.at(key), key);
  }
  template <class T>
  T get(const std::string& key, T fallback) {
    return optional<T>(key).value_or(fallback);
  }
  template <class T>
  T required(const std::string& key) {
    auto value = optional<T>(key);
    if (!value) fail_field(key, "is missing");
    return *value;
  }
  double number(const std::string& key, double fallback, double min, double max, bool min_open = false) {
    const double value = get<double>(key, fallback);
    if (value < min || value > max || (min_open && value == min))
      fail_field(key, fmt::format("is {}, expected a value in {}{}, {}]", value, min_open ? "(" : "[", min, max));
    return value;
  }
  std::size_t count(const std::string& key, std::size_t fallback, std::size_t min, std::size_t max) {
    // Beyond int64 a value would wrap in the conversion below: report it as written.
    if (node_.contains(key) && node_.at(key).is_number_unsigned() && node_.at(key).get<std::uint64_t>() > max)
      fail_field(key, fmt::format("is {}, expected an integer in [{}, {}]", node_.at(key).dump(), min, max));
    const auto value = get<std::int64_t>(key, static_cast<std::int64_t>(fallback));
    if (value < static_cast<std::int64_t>(min) || value > static_cast<std::int64_t>(max))
      fail_field(key, fmt::format("is {}, expected an integer in [{}, {}]", value, min, max));
    return static_cast<std::size_t>(value);
  }
  std::optional<Table> table(const std::string& key) {
    used_.insert(key);
    if (!node_.contains(key)) return std::nullopt;
    return Table(node_.at(key), name(key), origin_);
  }
  const json& raw(const std::string& key) {
    used_.insert(key);
    if (!node_.contains(key)) fail_field(key, "is missing");
    return node_.at(key);
  }
  // A key asked about is a known one, so that the list of an unknown field's alternatives holds it.
  bool has(const std::string& key) {
    used_.insert(key);
    return node_.contains(key);
  }

  // A string field naming one of a fixed set of values; the first is the default. A value not in
  // the set is reported with the whole set, each with its note (e.g. which one the reference uses).
  template <class E>
  struct Option {
    const char* name;
    E value;
    const char* note = nullptr;
  };
  template <class E>
  E choice(const std::string& key, std::initializer_list<Option<E>> options) {
    const auto value = get<std::string>(key, options.begin()->name);
    for (const Option<E>& o : options)
      if (value == o.name) return o.value;
    std::string expected;
    for (std::size_t i = 0; i < options.size(); ++i) {
      const Option<E>& o = options.begin()[i];
      if (i > 0) expected += i + 1 == options.size() ? " or " : ", ";
      expected += fmt::format("'{}'{}", o.name, o.note ? fmt::format(" ({})", o.note) : "");
    }
    fail_field(key, fmt::format("is '{}', expected {}", value, expected));
  }

  // Every key present must have been read.
  void finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (!used_.count(it.key()))
        throw ConfigError(fmt::format("{}: unknown field '{}'; expected one of: {}", origin_, name(it.key()),
                                      fmt::join(used_, ", ")));
  }

  [[noreturn]] void fail_field(const std::string& key, const std::string& what) const {
    throw ConfigError(fmt::format("{}: field '{}' {}", origin_, name(key), what));
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(fmt::format("{}: '{}' {}", origin_, path_.empty() ? "(top level)" : path_, what));
  }
  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  template <class T>
  T convert(const json& value, const std::string& key) const {
    try {
      if constexpr (std::is_same_v<T, bool>) {
        if (!value.is_boolean()) fail_field(key, fmt::format("is {}, expected true or false", value.dump()));
      } else if constexpr (std::is_integral_v<T>) {
        if (!value.is_number_integer()) fail_field(key, fmt::format("is {}, expected an integer", value.dump()));
        // A negative number must not wrap around into a huge unsigned one.
        if (std::is_unsigned_v<T> && !value.is_number_unsigned())
          fail_field(key, fmt::format("is {}, expected a non-negative integer", value.dump()));
      } else if constexpr (std::is_floating_point_v<T>) {
        if (!value.is_number()) fail_field(key, fmt::format("is {}, expected a number", value.dump()));
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!value.is_string()) fail_field(key, fmt::format("is {}, expected a string", value.dump()));
      }
      return value.get<T>();
    } catch (const json::exception& e) {
      fail_field(key, fmt::format("has the wrong type: {}", value.dump()));
    }
  }

  const json& node_;
  std::string path_;
  const std::string& origin_;
  std::set<std::string> used_;
};

json toml_to_json(const std::string& text, const std::string& origin) {
  try {
    const toml::table table = toml::parse(text, origin);
    std::ostringstream out;
    out << toml::json_formatter{table};
    return json::parse(out.str());
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(fmt::format("{}:{}:{}: {}", origin, where.line, where.column, e.description()));
  } catch (const json::exception& e) {  // valid TOML holding something JSON cannot carry
    throw ConfigError(fmt::format("{}: cannot be read as a configuration: {}", origin, e.what()));
  }
}

TraverseSpec read_traverse(Table t) {
  TraverseSpec spec;
  if (auto folder = t.optional<std::string>("folder")) spec.folder = *folder;
  spec.pattern = t.get<std::string>("pattern", "*");
  if (auto list = t.optional<std::string>("list")) spec.list = *list;
  if (spec.folder.empty() == spec.list.empty()) t.fail("needs exactly one of 'folder' or 'list'");
  t.finish();
  return spec;
}

PlaceRange read_range(Table& t, const std::string& key) {
  const json& node = t.raw(key);
  if (!node.is_array() || node.size() != 2 || !node[0].is_number_unsigned() || !node[1].is_number_unsigned())
    t.fail_field(key, fmt::format("is {}, expected [first, last) as two non-negative integers", node.dump()));
  PlaceRange range{node[0].get<std::size_t>(), node[1].get<std::size_t>()};
  if (range.last <= range.first)
    t.fail_field(key, fmt::format("is [{}, {}), expected first < last", range.first, range.last));
  return range;
}

template <class T>
std::vector<T> read_list(Table& t, const std::string& key, std::vector<T> fallback, long long min, long long max) {
  if (!t.has(key)) {
    t.optional<json>(key);
    return fallback;
  }
  const json& node = t.raw(key);
  if (!node.is_array()) t.fail_field(key, fmt::format("is {}, expected a list of integers", node.dump()));
  std::vector<T> values;
  for (const json& v : node) {
    if (!v.is_number_integer() || v.get<long long>() < min || v.get<long long>() > max)
      t.fail_field(key, fmt::format("holds {}, expected integers in [{}, {}]", v.dump(), min, max));
    values.push_back(v.get<T>());
  }
  return values;
}

void read_network(Table t, ExpertConfig& e) {
  e.excitatory = t.count("excitatory", e.excitatory, 1, 100000);
  e.exc.tau_ge_ms = t.number("tau_ge_ms", e.exc.tau_ge_ms, 0.0, 1e6, true);
  e.exc.tau_gi_ms = t.number("tau_gi_ms", e.exc.tau_gi_ms, 0.0, 1e6, true);
  e.inh.tau_ge_ms = e.exc.tau_ge_ms;
  e.inh.tau_gi_ms = e.exc.tau_gi_ms;
  e.exc.theta_plus_mv = t.number("theta_plus_mv", e.exc.theta_plus_mv, 0.0, 100.0);
  e.exc.tau_theta_ms = t.number("tau_theta_ms", e.exc.tau_theta_ms, 0.0, 1e12, true);
  e.stdp.nu_pre = t.number("nu_pre", e.stdp.nu_pre, 0.0, 1.0);
  e.stdp.nu_post = t.number("nu_post", e.stdp.nu_post, 0.0, 1.0);
  e.stdp.pre_sign = t.choice<models::PreTermSign>("pre_sign", {{"potentiate", models::PreTermSign::Potentiate, "reference code"},
                                                                 {"depress", models::PreTermSign::Depress, "Diehl & Cook"}});
  e.w_exc_to_inh = static_cast<float>(t.number("w_exc_to_inh", e.w_exc_to_inh, 0.0, 1e4));
  e.w_inh_to_exc = static_cast<float>(t.number("w_inh_to_exc", e.w_inh_to_exc, 0.0, 1e4));
  e.dt_ms = t.number("dt_ms", e.dt_ms, 0.0, 10.0, true);
  t.finish();
}

void read_training(Table t, ExpertConfig& e) {
  e.training_rule = t.choice<TrainingRule>(
      "rule", {{"unsupervised", TrainingRule::Unsupervised, "reference"}, {"place-labelled", TrainingRule::PlaceLabelled}});
  e.epochs = static_cast<int>(t.count("epochs", static_cast<std::size_t>(e.epochs), 1, 100000));
  e.assignment_epochs = static_cast<int>(t.count("assignment_epochs", static_cast<std::size_t>(e.assignment_epochs), 1, 100000));
  if (e.assignment_epochs > e.epochs)
    t.fail_field("assignment_epochs", fmt::format("is {}, expected at most epochs = {}", e.assignment_epochs, e.epochs));
  e.stimulus_ms = t.number("stimulus_ms", e.stimulus_ms, 0.0, 1e6, true);
  e.rest_ms = t.number("rest_ms", e.rest_ms, 0.0, 1e6);
  e.initial_rest_ms = t.number("initial_rest_ms", e.initial_rest_ms, 0.0, 1e6);
  e.intensity = t.number("intensity", e.intensity, 0.0, 1e6, true);
  e.normalisation_total = t.number("normalisation_total", e.normalisation_total, 0.0, 1e6, true);
  t.finish();
}

void read_variants(Table t, ExpertConfig& e) {
  e.renormalise_after_training = t.get<bool>("renormalise_after_training", e.renormalise_after_training);
  e.theta_at_test = t.choice<ThetaAtTest>(
      "theta_at_test", {{"learned", ThetaAtTest::Learned}, {"mean", ThetaAtTest::Mean}, {"uniform", ThetaAtTest::Uniform}});
  if (e.theta_at_test == ThetaAtTest::Uniform) {
    if (!t.has("theta_test_mv"))
      t.fail_field("theta_test_mv", "is missing: theta_at_test = \"uniform\" needs the one theta (mV) every neuron gets");
    e.theta_test_mv = t.number("theta_test_mv", e.theta_test_mv, 0.0, 1e3);
  } else if (t.has("theta_test_mv")) {
    t.fail_field("theta_test_mv", "is only used with theta_at_test = \"uniform\"");
  }
  e.weights_at_test = t.choice<WeightsAtTest>(
      "weights_at_test", {{"learned", WeightsAtTest::Learned, "reference"}, {"standardised", WeightsAtTest::Standardised}});
  e.input_gain_rule = t.choice<InputGain>(
      "input_gain", {{"none", InputGain::None, "reference"}, {"calibrated", InputGain::Calibrated}});
  if (t.has("input_gain_power") && e.input_gain_rule != InputGain::Calibrated)
    t.fail_field("input_gain_power", "is only used with input_gain = \"calibrated\"");
  e.input_gain_power = t.number("input_gain_power", e.input_gain_power, 0.0, 4.0, true);
  if (t.has("input_gain_max")) {  // no default value: unbounded unless given
    if (e.input_gain_rule != InputGain::Calibrated)
      t.fail_field("input_gain_max", "is only used with input_gain = \"calibrated\"");
    e.input_gain_max = t.number("input_gain_max", 1.0, 1.0, 1e6);
  }
  e.input_coding = t.choice<InputCoding>(
      "input_coding", {{"intensity", InputCoding::Intensity, "reference"}, {"on-off", InputCoding::OnOff}});
  e.inputs = std::size_t(kPlaceSide * kPlaceSide) * (e.input_coding == InputCoding::OnOff ? 2 : 1);
  e.input_delays = t.choice<InputDelays>(
      "input_delays", {{"per-synapse", InputDelays::PerSynapse, "reference"}, {"per-source", InputDelays::PerSource}});
  e.rest_integration = t.choice<RestIntegration>(
      "rest_integration", {{"stepped", RestIntegration::Stepped, "reference"}, {"closed-form", RestIntegration::ClosedForm}});
  e.query.mode = t.choice<QueryMode>("query_mode", {{"exact", QueryMode::Exact}, {"mean-drive", QueryMode::MeanDrive}});
  e.query.dt_ms = t.number("query_dt_ms", e.query.dt_ms, 0.0, 10.0, true);
  e.query.stimulus_ms = t.number("query_stimulus_ms", e.query.stimulus_ms, 0.0, 1e6, true);
  t.finish();
}

}  // namespace

ProtocolConfig parse_protocol_config(const std::string& text, const std::string& format, const std::string& origin,
                                     const std::filesystem::path& base_folder,
                                     const std::optional<std::filesystem::path>& data_root_override) {
  json document;
  if (format == "toml") {
    document = toml_to_json(text, origin);
  } else if (format == "json") {
    try {
      document = json::parse(text);
    } catch (const json::exception& e) {  // a syntax error, or a number too large for a double
      throw ConfigError(fmt::format("{}: not valid JSON: {}", origin, e.what()));
    }
  } else {
    throw ConfigError(fmt::format("{}: unknown configuration format '{}', expected .toml or .json", origin, format));
  }

  ProtocolConfig c;
  c.file = origin;
  Table top(document, "", origin);
  c.protocol = top.required<std::string>("protocol");
  // The name becomes the default output folder and appears in every result file.
  const bool plain = !c.protocol.empty() && c.protocol.front() != '.' &&
                     std::all_of(c.protocol.begin(), c.protocol.end(), [](unsigned char ch) {
                       return std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.';
                     });
  if (!plain)
    top.fail_field("protocol", fmt::format("is '{}', expected a name of letters, digits, '-', '_' and '.' not starting "
                                           "with '.' (it names the default output folder)",
                                           c.protocol));
  c.seed = top.get<std::uint64_t>("seed", 0);
  c.threads = static_cast<unsigned>(top.count("threads", 0, 0, 1024));

  auto data = top.table("data");
  if (!data) top.fail_field("data", "is missing");
  const std::filesystem::path root = data->get<std::string>("root", ".");
  c.data_root = data_root_override ? *data_root_override : (root.is_absolute() ? root : base_folder / root);
  const json& refs = data->raw("reference");
  if (refs.is_array()) {
    for (std::size_t i = 0; i < refs.size(); ++i)
      c.references.push_back(read_traverse(Table(refs[i], data->name(fmt::format("reference[{}]", i)), origin)));
  } else {
    c.references.push_back(read_traverse(Table(refs, data->name("reference"), origin)));
  }
  if (c.references.empty()) data->fail_field("reference", "is empty, expected at least one reference traverse");
  if (!data->has("query")) data->fail_field("query", "is missing");
  c.query = read_traverse(*data->table("query"));
  if (auto filter = data->optional<std::string>("frame_filter")) c.frame_filter = *filter;
  data->finish();

  auto places = top.table("places");
  if (!places) top.fail_field("places", "is missing");
  c.calibration = read_range(*places, "calibration");
  c.test = read_range(*places, "test");
  c.block_size = places->count("block_size", 25, 1, 100000);
  places->finish();
  if (c.calibration.last > c.test.first && c.test.last > c.calibration.first)
    throw ConfigError(fmt::format("{}: places.calibration [{}, {}) and places.test [{}, {}) overlap; tuning must "
                                  "not see the test places",
                                  origin, c.calibration.first, c.calibration.last, c.test.first, c.test.last));

  if (auto gt = top.table("ground_truth")) {
    c.tolerance = gt->count("tolerance", 0, 0, 100000);
    if (gt->has("also_tolerance")) c.also_tolerance = gt->count("also_tolerance", 0, 0, 100000);
    if (auto file = gt->optional<std::string>("file")) {
      if (gt->has("tolerance") || gt->has("also_tolerance"))
        gt->fail_field("file", "excludes 'tolerance' and 'also_tolerance': the file says which places are correct");
      c.truth_file = *file;
    }
    gt->finish();
  }
  if (auto network = top.table("network")) read_network(*network, c.expert);
  if (auto training = top.table("training")) read_training(*training, c.expert);
  if (auto variants = top.table("variants")) read_variants(*variants, c.expert);
  if (auto reg = top.table("regularisation")) {
    c.theta_h_grid = read_list<std::uint32_t>(*reg, "theta_h_grid", c.theta_h_grid, 0, 1000000);
    if (c.theta_h_grid.empty()) reg->fail_field("theta_h_grid", "is empty, expected at least one value");
    c.fusion = reg->choice<FusionRule>("fusion", {{"mean-count", FusionRule::MeanCount, "reference"},
                                                  {"inverse-activity", FusionRule::InverseActivity},
                                                  {"per-expert-normalised", FusionRule::PerExpertNormalised},
                                                  {"first-spike", FusionRule::FirstSpike}});
    c.theta_test_grid_mv = read_list<int>(*reg, "theta_test_grid_mv", {}, 1, 1000);
    if (!c.theta_test_grid_mv.empty() && c.expert.theta_at_test != ThetaAtTest::Uniform)
      reg->fail_field("theta_test_grid_mv", "is only used with variants.theta_at_test = \"uniform\"");
    if (reg->has("theta_test_grid_mv") && c.theta_test_grid_mv.empty())
      reg->fail_field("theta_test_grid_mv", "is empty, expected at least one value");
    using Transfer = ProtocolConfig::ThetaHTransfer;
    c.theta_h_transfer = reg->choice<Transfer>(
        "theta_h_transfer", {{"unchanged", Transfer::Unchanged, "reference"}, {"per-recorded-place", Transfer::PerRecordedPlace}});
    reg->finish();
  }
  if (auto ev = top.table("evaluation")) {
    c.sequence_lengths = read_list<int>(*ev, "sequence_lengths", c.sequence_lengths, 1, 1000);
    c.sad = ev->get<bool>("sad", c.sad);
    c.single_snn = ev->get<bool>("single_snn", c.single_snn);
    c.templates = ev->get<bool>("templates", c.templates);
    c.recommended = ev->get<bool>("recommended", c.recommended);
    ev->finish();
  }
  top.finish();
  // Recorded first-spike times are 16-bit steps: a longer presentation fails here, not after training.
  for (const Pass pass : {Pass::Record, Pass::Query}) {
    const Step steps = presentation_steps(c.expert, pass);
    if (steps < kNoFirstSpike) continue;
    const std::string fields = uses_mean_drive(c.expert, pass)
                                   ? fmt::format("variants.query_stimulus_ms = {} at variants.query_dt_ms = {}",
                                                 c.expert.query.stimulus_ms, c.expert.query.dt_ms)
                                   : fmt::format("training.stimulus_ms + training.rest_ms = {} + {} at "
                                                 "network.dt_ms = {}",
                                                 c.expert.stimulus_ms, c.expert.rest_ms, c.expert.dt_ms);
    throw ConfigError(fmt::format("{}: {} make presentations of {} steps, expected at most {} (first-spike times are "
                                  "recorded in 16 bits)",
                                  origin, fields, steps, kNoFirstSpike - 1));
  }
  return c;
}

ProtocolConfig load_protocol_config(const std::filesystem::path& file,
                                    const std::optional<std::filesystem::path>& data_root_override) {
  std::ifstream in(file);
  if (!in) throw ConfigError(fmt::format("cannot read configuration file {}", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  const std::string extension = file.extension().string();
  const std::string format = extension == ".toml" ? "toml" : extension == ".json" ? "json" : extension;
  return parse_protocol_config(text.str(), format, file.string(), file.parent_path(), data_root_override);
}

std::uint32_t ProtocolConfig::test_theta_h(std::uint32_t calibrated) const {
  if (theta_h_transfer == ThetaHTransfer::Unchanged || calibration.size() == 0) return calibrated;
  return static_cast<std::uint32_t>(
      std::llround(double(calibrated) * double(test.size()) / double(calibration.size())));
}

}  // namespace neuroshard::ensemble
