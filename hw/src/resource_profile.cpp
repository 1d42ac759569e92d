#include "neuroshard/hw/resource_profile.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "neuroshard/core/data_directory.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"

namespace neuroshard::hw {

namespace {

using nlohmann::json;

// Reads the fields of one JSON object, remembers which were read, and rejects the others so
// that a misspelt field is an error rather than a silently ignored default.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string origin, std::string path)
      : object_(object), origin_(std::move(origin)), path_(std::move(path)) {
    if (!object_.is_object()) fail(path_.empty() ? "the document" : "field '" + path_ + "'", "an object", object_);
  }

  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
    const json& v = get(key, "an integer");
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
      fail(field(key), fmt::format("an integer in {} .. {}", lo, hi), v);
    return v.get<std::int64_t>();
  }
  double number(const std::string& key, double lo, double hi) {
    const json& v = get(key, "a number");
    if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi))
      fail(field(key), fmt::format("a number in {} .. {}", lo, hi), v);
    return v.get<double>();
  }
  bool boolean(const std::string& key) {
    const json& v = get(key, "true or false");
    if (!v.is_boolean()) fail(field(key), "true or false", v);
    return v.get<bool>();
  }
  std::string text(const std::string& key) {
    const json& v = get(key, "a string");
    if (!v.is_string() || v.get<std::string>().empty()) fail(field(key), "a non-empty string", v);
    return v.get<std::string>();
  }
  std::vector<std::string> texts(const std::string& key) {
    const json& v = get(key, "an array of strings");
    if (!v.is_array()) fail(field(key), "an array of strings", v);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) fail(fmt::format("field '{}[{}]'", join(key), i), "a string", v[i]);
      out.push_back(v[i].get<std::string>());
    }
    return out;
  }
  ObjectReader object(const std::string& key) { return ObjectReader(get(key, "an object"), origin_, join(key)); }

  // Call after the last field: any field not read is unknown.
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!read_.count(it.key())) {
        std::string known;
        for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
        throw ProfileError(fmt::format("{}: unknown field '{}'; expected one of: {}", origin_, join(it.key()), known));
      }
  }

 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string field(const std::string& key) const { return "field '" + join(key) + "'"; }
  const json& get(const std::string& key, std::string_view expected) {
    read_.insert(key);
    auto it = object_.find(key);
    if (it == object_.end()) throw ProfileError(fmt::format("{}: missing {} ({})", origin_, field(key), expected));
    return *it;
  }
  [[noreturn]] void fail(const std::string& what, std::string_view expected, const json& got) const {
    throw ProfileError(fmt::format("{}: {} must be {}, got {}", origin_, what, expected, got.dump()));
  }

  const json& object_;
  std::string origin_, path_;
  std::set<std::string> read_;
};

constexpr std::int64_t kHuge = std::int64_t{1} << 40;

OperationCost read_cost(ObjectReader& costs, const std::string& key) {
  ObjectReader r = costs.object(key);
  OperationCost c{r.number("energy_pj", 0, 1e9), r.number("time_ns", 0, 1e9)};
  r.finish();
  return c;
}

json cost_json(const OperationCost& c) { return {{"energy_pj", c.energy_pj}, {"time_ns", c.time_ns}}; }

}  // namespace

ResourceProfile parse_profile(const json& document, std::string_view origin) {
  ObjectReader top(document, std::string(origin), "");
  ResourceProfile p;
  p.name = top.text("name");
  p.description = top.text("description");
  p.sources = top.texts("sources");
  p.notes = top.texts("notes");

  ObjectReader core = top.object("core");
  p.core.compartments = core.integer("compartments", 1, kHuge);
  p.core.input_axons = core.integer("input_axons", 1, kHuge);
  p.core.output_axons = core.integer("output_axons", 1, kHuge);
  p.core.synapse_memory_bits = core.integer("synapse_memory_bits", 1, kHuge);
  p.core.threshold_configurations = core.integer("threshold_configurations", 0, kHuge);
  p.core.compartment_configurations = core.integer("compartment_configurations", 1, kHuge);
  p.core.synapse_configurations = core.integer("synapse_configurations", 1, kHuge);
  core.finish();

  ObjectReader syn = top.object("synapse_encoding");
  p.synapses.block_max_synapses = syn.integer("block_max_synapses", 1, kHuge);
  p.synapses.block_header_bits = syn.integer("block_header_bits", 0, 4096);
  p.synapses.word_bits = syn.integer("word_bits", 1, 4096);
  // Wider weights than the chip's mantissas would be billed in synapse memory but never stored.
  p.synapses.max_weight_bits = syn.integer("max_weight_bits", 1, fixed::kWeightMantissaBits);
  p.synapses.delay_bits = syn.integer("delay_bits", 0, 16);
  p.synapses.sparse_index_bits = syn.integer("sparse_index_bits", 1, 32);
  p.synapses.learning_tag_bits = syn.integer("learning_tag_bits", 0, 32);
  syn.finish();

  ObjectReader neurons = top.object("neurons");
  p.neurons.max_refractory_steps = neurons.integer("max_refractory_steps", 0, kHuge);
  p.neurons.max_axon_delay_steps = neurons.integer("max_axon_delay_steps", 0, 65535);
  p.neurons.dendritic_accumulator_bits = neurons.integer("dendritic_accumulator_bits", 8, 32);
  p.neurons.programmable_neurons = neurons.boolean("programmable_neurons");
  p.neurons.v_min_power_of_two = neurons.boolean("v_min_power_of_two");
  neurons.finish();

  ObjectReader chip = top.object("chip");
  p.chip.cores_per_chip = chip.integer("cores_per_chip", 1, kHuge);
  p.chip.cores_per_tile = chip.integer("cores_per_tile", 1, kHuge);
  p.chip.tiles_x = chip.integer("tiles_x", 1, kHuge);
  p.chip.tiles_y = chip.integer("tiles_y", 1, kHuge);
  p.chip.chips_per_row = chip.integer("chips_per_row", 1, kHuge);
  p.chip.static_power_w = chip.number("static_power_w", 0, 1e6);
  chip.finish();
  if (p.chip.cores_per_tile * p.chip.tiles_x * p.chip.tiles_y != p.chip.cores_per_chip)
    throw ProfileError(fmt::format("{}: field 'chip.cores_per_chip' = {} must equal cores_per_tile x tiles_x x tiles_y "
                                   "= {} x {} x {}", origin, p.chip.cores_per_chip, p.chip.cores_per_tile,
                                   p.chip.tiles_x, p.chip.tiles_y));

  ObjectReader costs = top.object("costs");
  p.costs.synaptic_op = read_cost(costs, "synaptic_op");
  p.costs.synaptic_update = read_cost(costs, "synaptic_update");
  p.costs.neuron_update_active = read_cost(costs, "neuron_update_active");
  p.costs.neuron_update_inactive = read_cost(costs, "neuron_update_inactive");
  p.costs.spike_in_tile = read_cost(costs, "spike_in_tile");
  p.costs.hop_east_west = read_cost(costs, "hop_east_west");
  p.costs.hop_north_south = read_cost(costs, "hop_north_south");
  p.costs.chip_crossing = read_cost(costs, "chip_crossing");
  ObjectReader barrier = costs.object("barrier");
  p.costs.barrier_ns_one_tile = barrier.number("one_tile_ns", 0, 1e9);
  p.costs.barrier_ns_at_max = barrier.number("at_max_tiles_ns", 0, 1e9);
  p.costs.barrier_max_tiles = barrier.integer("max_tiles", 1, kHuge);
  barrier.finish();
  costs.finish();
  top.finish();
  return p;
}

ResourceProfile load_profile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ProfileError(fmt::format("{}: cannot open the profile file", file.string()));
  json document;
  try {
    document = json::parse(in);
  } catch (const json::parse_error& e) {
    throw ProfileError(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
  return parse_profile(document, file.string());
}

std::filesystem::path builtin_profile_directory() { return data_directory() / "profiles"; }

ResourceProfile builtin_profile(std::string_view name) {
  const auto file = builtin_profile_directory() / (std::string(name) + ".json");
  if (!std::filesystem::exists(file))
    throw ProfileError(fmt::format("no built-in hardware profile '{}' (looked for {}); built-in: loihi1, loihi2", name,
                                   file.string()));
  return load_profile(file);
}

double ResourceProfile::barrier_ns(std::int64_t tiles) const {
  if (tiles <= 1 || costs.barrier_max_tiles <= 1) return costs.barrier_ns_one_tile;
  const double slope = (costs.barrier_ns_at_max - costs.barrier_ns_one_tile) / double(costs.barrier_max_tiles - 1);
  return costs.barrier_ns_one_tile + slope * double(tiles - 1);
}

json ResourceProfile::to_json() const {
  return {
      {"name", name},
      {"description", description},
      {"sources", sources},
      {"notes", notes},
      {"core",
       {{"compartments", core.compartments},
        {"input_axons", core.input_axons},
        {"output_axons", core.output_axons},
        {"synapse_memory_bits", core.synapse_memory_bits},
        {"threshold_configurations", core.threshold_configurations},
        {"compartment_configurations", core.compartment_configurations},
        {"synapse_configurations", core.synapse_configurations}}},
      {"synapse_encoding",
       {{"block_max_synapses", synapses.block_max_synapses},
        {"block_header_bits", synapses.block_header_bits},
        {"word_bits", synapses.word_bits},
        {"max_weight_bits", synapses.max_weight_bits},
        {"delay_bits", synapses.delay_bits},
        {"sparse_index_bits", synapses.sparse_index_bits},
        {"learning_tag_bits", synapses.learning_tag_bits}}},
      {"neurons",
       {{"max_refractory_steps", neurons.max_refractory_steps},
        {"max_axon_delay_steps", neurons.max_axon_delay_steps},
        {"dendritic_accumulator_bits", neurons.dendritic_accumulator_bits},
        {"programmable_neurons", neurons.programmable_neurons},
        {"v_min_power_of_two", neurons.v_min_power_of_two}}},
      {"chip",
       {{"cores_per_chip", chip.cores_per_chip},
        {"cores_per_tile", chip.cores_per_tile},
        {"tiles_x", chip.tiles_x},
        {"tiles_y", chip.tiles_y},
        {"chips_per_row", chip.chips_per_row},
        {"static_power_w", chip.static_power_w}}},
      {"costs",
       {{"synaptic_op", cost_json(costs.synaptic_op)},
        {"synaptic_update", cost_json(costs.synaptic_update)},
        {"neuron_update_active", cost_json(costs.neuron_update_active)},
        {"neuron_update_inactive", cost_json(costs.neuron_update_inactive)},
        {"spike_in_tile", cost_json(costs.spike_in_tile)},
        {"hop_east_west", cost_json(costs.hop_east_west)},
        {"hop_north_south", cost_json(costs.hop_north_south)},
        {"chip_crossing", cost_json(costs.chip_crossing)},
        {"barrier",
         {{"one_tile_ns", costs.barrier_ns_one_tile},
          {"at_max_tiles_ns", costs.barrier_ns_at_max},
          {"max_tiles", costs.barrier_max_tiles}}}}},
  };
}

}  // namespace neuroshard::hw
