#pragma once
// A neuromorphic chip described as data (hw/profiles/*.json): what one core holds, how synapse
// memory is counted, what the compartment arithmetic can express, how cores form chips, and what
// every operation costs. Loading validates every field and names the one that is wrong.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::hw {

// A profile file or document is malformed; the message names the file and the field.
class ProfileError : public Error {
 public:
  using Error::Error;
};

struct CoreLimits {
  std::int64_t compartments = 0;
  std::int64_t input_axons = 0;
  std::int64_t output_axons = 0;
  std::int64_t synapse_memory_bits = 0;
  std::int64_t threshold_configurations = 0;    // distinct thresholds per core; 0: one per compartment
  std::int64_t compartment_configurations = 0;  // distinct (du, dv, refractory, ...) per core
  std::int64_t synapse_configurations = 0;      // distinct synapse formats per core
};

// Synapses are stored per input axon in blocks of up to block_max_synapses, each with a header,
// each rounded up to whole words. A dense block covers consecutive targets; a sparse block
// stores a target index with every synapse.
struct SynapseEncoding {
  std::int64_t block_max_synapses = 0;
  std::int64_t block_header_bits = 0;
  std::int64_t word_bits = 0;
  std::int64_t max_weight_bits = 0;
  std::int64_t delay_bits = 0;           // per synapse, when a group has non-zero delays
  std::int64_t sparse_index_bits = 0;
  std::int64_t learning_tag_bits = 0;    // per synapse, when a group is plastic
};

struct NeuronCapabilities {
  std::int64_t max_refractory_steps = 0;
  std::int64_t max_axon_delay_steps = 0;
  std::int64_t dendritic_accumulator_bits = 0;  // per-step input sum, with sign
  bool programmable_neurons = false;            // custom neuron programs (hold-off timer, per-neuron threshold)
  bool v_min_power_of_two = false;              // the lower bound of v is -(2^k - 1) only
};

struct ChipLayout {
  std::int64_t cores_per_chip = 0;
  std::int64_t cores_per_tile = 0;
  std::int64_t tiles_x = 0, tiles_y = 0;   // the chip's mesh of tiles
  std::int64_t chips_per_row = 0;          // chips of a system are laid out in rows of this many
  double static_power_w = 0;               // per chip
};

// Energy (pJ) and time (ns) of one operation.
struct OperationCost {
  double energy_pj = 0, time_ns = 0;
};

struct OperationCosts {
  OperationCost synaptic_op, synaptic_update, neuron_update_active, neuron_update_inactive;
  OperationCost spike_in_tile, hop_east_west, hop_north_south, chip_crossing;
  double barrier_ns_one_tile = 0, barrier_ns_at_max = 0;
  std::int64_t barrier_max_tiles = 0;   // the tile count at which barrier_ns_at_max was measured
};

struct ResourceProfile {
  std::string name, description;
  std::vector<std::string> sources, notes;
  CoreLimits core;
  SynapseEncoding synapses;
  NeuronCapabilities neurons;
  ChipLayout chip;
  OperationCosts costs;

  // Barrier synchronisation time for `tiles` tiles in use: linear in the tile count through the
  // two published points, extrapolated beyond them.
  double barrier_ns(std::int64_t tiles) const;
  nlohmann::json to_json() const;
};

// Parses and validates a profile document; `origin` (a file name) prefixes every error.
ResourceProfile parse_profile(const nlohmann::json& document, std::string_view origin);
ResourceProfile load_profile(const std::filesystem::path& file);
// The profiles shipped with neuroshard ("loihi1", "loihi2"), from the profiles/ folder of the
// data folder (data_directory(), core/data_directory.hpp): <prefix>/share/neuroshard/profiles.
ResourceProfile builtin_profile(std::string_view name);
std::filesystem::path builtin_profile_directory();

}  // namespace neuroshard::hw
