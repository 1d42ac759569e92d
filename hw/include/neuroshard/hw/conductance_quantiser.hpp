#pragma once
// The conductance-based expert as it runs on cores with programmable neurons: no mapping onto
// current-based compartments, the reference's equations in integers (FixedConductanceCompartment)
// and 8-bit conductance weights. Voltages get the largest power-of-two scale (v units per mV) at
// which every potential and threshold fits 24 bits; conductances 2^13 units per leak conductance;
// dt/tau_m a 16-bit multiplier with its shift; conductance decays 12 bits. The network runs at the
// mapped network's hardware step (the one its delays fit), with the reference's own step as
// substeps of it, and with the mapped network's delays.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

struct ConductancePopulationQuantisation {
  std::string name;
  double scale_per_mv = 0;                // v units per mV
  std::string scale_reason;
  int conductance_shift = 0;              // 2^shift g units per leak conductance
  std::int32_t dge = 0, dgi = 0;          // per substep
  double dge_relative_error = 0, dgi_relative_error = 0;
  std::int32_t membrane_multiplier = 0;
  int membrane_shift = 0;
  double membrane_relative_error = 0;     // of dt / tau_m
  std::int32_t substeps = 0, refractory_steps = 0, holdoff_steps = 0;
  std::size_t distinct_thresholds = 0;
  double max_threshold_error_mv = 0;
};

struct ConductanceQuantisationReport {
  QuantiserOptions options;
  std::vector<ConductancePopulationQuantisation> populations;
  std::vector<GroupQuantisation> groups;  // units: leak conductances per step
  std::int64_t accumulator_limit = 0;
  std::vector<std::string> notes;
  nlohmann::json to_json() const;
};

// The expert as integer conductance programs (FixedConductanceCompartment) and synapse groups, at
// the hardware step: a rewrite of its spec, model by model (twins.hpp), keeping populations,
// projections, monitors and the input population.
struct FixedConductanceForm {
  NetworkSpec spec;
  ConductanceQuantisationReport report;
};

// `mapped` gives the hardware step and the delays in its steps (map_to_current of the same
// expert and profile). Throws ParameterError when the profile has no programmable neurons, the
// hardware step is not a whole multiple of the reference's, or a delay exceeds the profile.
FixedConductanceForm quantise_conductance(const NetworkSpec& reference, const NetworkSpec& mapped,
                                          const ResourceProfile& profile, const QuantiserOptions& options = {});

}  // namespace neuroshard::hw
