#pragma once
// Turns the float current-based form of an expert into the integer one a Loihi-style core runs:
// 12-bit decays, 17-bit threshold mantissas (<< 6), n-bit weight mantissas with one exponent
// per synapse group, 13-bit bias mantissas with an exponent, v_min, refractory and hold-off
// counts. Each population has its own voltage scale (v units per mV), the largest for which
// thresholds, the floor, biases and weights all fit. The choices where public emulators
// disagree (rounding, exponent order, -7) are in docs/hardware.md.
#include <cstdint>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

enum class WeightRounding {
  Nearest,     // half away from zero (nengo-loihi); the default
  Floor,       // lava
  TowardZero,  // brian2-loihi
};

// What to do when a core holds more distinct thresholds than it has threshold configurations.
enum class ThresholdPolicy {
  Cluster,     // replace them by the best k levels per core (optimal 1-D k-means); the default
  SplitCores,  // give the population more cores, neurons grouped by threshold (see allocator.hpp)
};

struct QuantiserOptions {
  int weight_bits = 8;  // 1 .. the profile's max_weight_bits; fewer bits drop low mantissa bits
  WeightRounding rounding = WeightRounding::Nearest;
  ThresholdPolicy thresholds = ThresholdPolicy::Cluster;
};

struct ThresholdQuantisation {
  std::size_t distinct_float = 0;        // distinct thresholds after rounding to mantissas
  std::size_t distinct_fixed = 0;        // distinct thresholds the cores hold
  std::size_t max_distinct_per_core = 0;
  std::int64_t configurations_per_core = 0;  // profile limit; 0: one per compartment
  bool representable = true;             // every threshold kept its own mantissa
  std::string fallback;                  // what was done when not representable
  double max_abs_error_mv = 0, mean_abs_error_mv = 0;  // fixed vs float thresholds
};

struct PopulationQuantisation {
  std::string name;
  double scale_per_mv = 0;               // v and u units per mV
  std::string scale_reason;              // the constraint that set the scale
  std::int32_t du = 0, dv = 0;
  double du_relative_error = 0, dv_relative_error = 0;
  std::int32_t bias_mantissa = 0;
  int bias_exponent = 0;
  double bias_error_mv = 0;
  std::int32_t v_min = 0;
  double v_min_mv = 0;                   // the floor the integers represent
  ThresholdQuantisation thresholds;
};

struct GroupQuantisation {
  std::string name;
  int exponent = 0, weight_bits = 0;
  std::string sign_mode;                 // excitatory, inhibitory or mixed
  std::string unit = "mV per step";      // of the two fields below: the target's quantity
  double unit_mv_per_step = 0;           // the value of one mantissa step, in `unit`
  double max_abs_error_mv_per_step = 0;
  double relative_rms_error = 0;         // rms error / rms weight
  // With a negative exponent each step's sum into a target is floored to whole activation units:
  // up to this much (in `unit`) is lost per step and target; 0 for exponents >= 0.
  double step_floor_mv_per_step = 0;
  std::size_t zeroed = 0, clipped = 0;   // non-zero weights that became 0; weights above the range
  std::int64_t worst_case_step_input = 0;  // target units, every source of the group firing in one step
  nlohmann::json to_json() const;
};

struct QuantisationReport {
  QuantiserOptions options;
  std::vector<PopulationQuantisation> populations;
  std::vector<GroupQuantisation> groups;
  std::int64_t accumulator_limit = 0;    // the largest per-step input the accumulator holds
  std::vector<std::string> notes;
  nlohmann::json to_json() const;
};

// The float-current form as integer compartments (FixedCompartment) and synapse groups
// (FixedDense, FixedOneToOne, FixedAllToAllButSelf), at the hardware step: a rewrite of its spec,
// model by model (twins.hpp), keeping populations, projections, monitors and the input population.
struct FixedForm {
  NetworkSpec spec;
  QuantisationReport report;
};

// The core of every neuron of a population (from the allocator), by population name, so that
// the threshold limit is applied per core; a population not listed shares one core's configurations.
using PopulationCores = std::map<std::string, std::vector<std::int32_t>, std::less<>>;

// `mapped` is a float-current form (map_to_current(...).spec).
FixedForm quantise(const NetworkSpec& mapped, const ResourceProfile& profile, const QuantiserOptions& options = {},
                   const PopulationCores& cores = {});

// Rounds x to an integer by the given rule.
std::int64_t round_weight(double x, WeightRounding rounding);

}  // namespace neuroshard::hw
