#pragma once
// The float and fixed twins of the models and wirings the hardware layer rewrites, in one place.
// The forms of a network are rewrites of its spec, population by population and projection by
// projection: the float-current form (map_to_current), its fixed-point form (quantise) and the
// fixed-point conductance program (quantise_conductance). Each form first analyses the whole
// network once (the hardware step, the scales), then asks every population's model for its twin
// here, and every projection's connectivity for its twin wiring.
//
// Twins<M> is the entry of model M: for each form it has a twin in, the twin model (Current,
// Fixed, FixedConductance) and a function computing the twin's parameters for a profile from M's
// parameters, the population's per-neuron values and the form's network-level context.
// WiringTwins<C> does the same for connectivity C. A population whose model has no twin in a
// form is kept as it is when nothing projects into it (an input source) and refused otherwise.
//
// Adding a model with a fixed twin: the model, its twin model, and its entry here (declared, and
// listed in TwinnedModels) with the entry's functions defined beside the form's machinery
// (current_mapping.cpp, quantiser.cpp, conductance_quantiser.cpp).
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/conductance_quantiser.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_conductance_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/hw/float_compartment.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/hw/resource_profile.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"

namespace neuroshard::hw {

// --- The forms' network-level contexts, computed once per network and handed to every entry.

// The float-current mapping, for one population.
struct CurrentContext {
  const ResourceProfile& profile;
  const MappingOptions& options;
  double reference_dt_ms = 0;
  std::int32_t step_multiple = 1;  // hardware step / reference step
  double hw_dt_ms = 0;
  double mean_input_rate_hz = 0;
  // The mean, over the population's neurons, of the summed weights they receive from the
  // network's sources into "ge": with the mean input rate, the mean input conductance.
  double source_weight_sum = 0;
};

// How a weight into one port of a model becomes a weight into its twin's port (the function
// keeps the reference mapping's order of operations, so the numbers stay the same bit for bit).
struct PortTwin {
  std::string port, twin_port;
  std::function<double(double)> weight;
};

template <class Parameters>
struct CurrentTwin {
  Parameters parameters;
  std::vector<PortTwin> ports;
};

// The fixed-point quantisers, for one population.
struct FixedContext {
  const ResourceProfile& profile;
  const QuantiserOptions& options;
  std::string name;                        // as the report names the population
  double reference_dt_ms = 0, hw_dt_ms = 0;
  std::int32_t substeps = 1;               // reference steps per hardware step
  double max_incoming_weight = 0;          // the largest |weight| of any projection into it
  std::span<const std::int32_t> cores{};   // core of every neuron (threshold limits per core), or empty
};

// A twin's integer parameters and how many of its integer units one weight of a projection into
// it is (its voltage scale, or its conductance unit).
template <class Parameters>
struct FixedTwin {
  Parameters parameters;
  double units_per_weight = 1;
};

// A projection's integer twin and the report of its synapse group.
struct FixedGroup {
  Wiring wiring;
  GroupQuantisation report;
  std::int64_t largest_input = 1;  // target units one spike of the largest weight adds
};

// The quantisers, for one projection.
struct WiringContext {
  const ResourceProfile& profile;
  const QuantiserOptions& options;
  std::string name;                 // as the report names the group
  double hw_dt_ms = 0;
  double units_per_weight = 1;      // the target's
  std::size_t source_size = 0, target_size = 0;
  const Wiring* delays = nullptr;   // the wiring whose delays the twin takes (the mapped form's); null: its own
};

// --- Models.

template <class M>
struct Twins;  // no entry: the model has no twin

template <>
struct Twins<models::LifCondAdaptive> {
  using Parameters = models::LifCondAdaptive::Parameters;
  using Current = FloatCompartment;
  using FixedConductance = FixedConductanceCompartment;
  // The excitatory neurons: theta folded into the thresholds, the mean input conductance into
  // the leak, the timer a hold-off or a stretched refractory hold; fills report.excitatory.
  static CurrentTwin<FloatCompartment::Parameters> current(const Parameters& p, const PopulationSpec& population,
                                                           const CurrentContext& context, MappingReport& report);
  static FixedTwin<FixedConductanceCompartment::Parameters> fixed_conductance(
      const Parameters& p, const PopulationSpec& population, const FixedContext& context,
      ConductancePopulationQuantisation& report);
};

template <>
struct Twins<models::LifCond> {
  using Parameters = models::LifCond::Parameters;
  using Current = FloatCompartment;
  using FixedConductance = FixedConductanceCompartment;
  // The inhibitory neurons; fills report.inhibitory.
  static CurrentTwin<FloatCompartment::Parameters> current(const Parameters& p, const PopulationSpec& population,
                                                           const CurrentContext& context, MappingReport& report);
  static FixedTwin<FixedConductanceCompartment::Parameters> fixed_conductance(
      const Parameters& p, const PopulationSpec& population, const FixedContext& context,
      ConductancePopulationQuantisation& report);
};

template <>
struct Twins<FloatCompartment> {
  using Parameters = FloatCompartment::Parameters;
  using Fixed = FixedCompartment;
  static FixedTwin<FixedCompartment::Parameters> fixed(const Parameters& p, const PopulationSpec& population,
                                                       const FixedContext& context, PopulationQuantisation& report);
};

template <class... M>
struct ModelList {};
using TwinnedModels = ModelList<models::LifCondAdaptive, models::LifCond, FloatCompartment>;

// --- Wirings.

template <class C>
struct WiringTwins;

// Weights through the target port's conversion; delays in whole hardware steps, clipped to the
// profile's axon delays (counted in report.delays_clipped); the integer twin's group shares one
// exponent.
template <>
struct WiringTwins<models::Dense> {
  static models::Dense current(const models::Dense& c, const PortTwin& port, const CurrentContext& context,
                               MappingReport& report);
  static FixedGroup fixed(const models::Dense& c, const WiringContext& context);
  static double largest_weight(const models::Dense& c);  // |weight|, in the form's units
};

template <>
struct WiringTwins<models::OneToOne> {
  static models::OneToOne current(const models::OneToOne& c, const PortTwin& port, const CurrentContext& context,
                                  MappingReport& report);
  static FixedGroup fixed(const models::OneToOne& c, const WiringContext& context);
  static double largest_weight(const models::OneToOne& c);  // |weight|, in the form's units
};

template <>
struct WiringTwins<models::AllToAllButSelf> {
  static models::AllToAllButSelf current(const models::AllToAllButSelf& c, const PortTwin& port,
                                         const CurrentContext& context, MappingReport& report);
  static FixedGroup fixed(const models::AllToAllButSelf& c, const WiringContext& context);
  static double largest_weight(const models::AllToAllButSelf& c);  // |weight|, in the form's units
};

template <class... C>
struct ConnectivityList {};
using TwinnedWirings = ConnectivityList<models::Dense, models::OneToOne, models::AllToAllButSelf>;

// Calls f.template operator()<M>() for the model M of `model` among TwinnedModels; false if none.
template <class F>
bool visit_twinned_model(const ModelSpec& model, F&& f) {
  return []<class... M>(ModelList<M...>, const ModelSpec& spec, F& visit) {
    return ((spec.is<M>() ? (visit.template operator()<M>(), true) : false) || ...);
  }(TwinnedModels{}, model, f);
}

// Calls f.template operator()<C>() for the connectivity C of `wiring` among TwinnedWirings.
template <class F>
bool visit_twinned_wiring(const Wiring& wiring, F&& f) {
  return []<class... C>(ConnectivityList<C...>, const Wiring& w, F& visit) {
    return ((w.is<C>() ? (visit.template operator()<C>(), true) : false) || ...);
  }(TwinnedWirings{}, wiring, f);
}

}  // namespace neuroshard::hw
