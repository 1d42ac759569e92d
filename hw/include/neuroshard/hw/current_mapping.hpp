#pragma once
// Maps the conductance-based expert onto current-based compartments (FloatCompartment), the
// only kind a Loihi-style core computes: a rewrite of the expert's spec, model by model
// (twins.hpp), into the spec of its float-current form. The approximation, documented in
// docs/hardware.md:
//  - voltages are measured from the reset potential (the hardware resets to 0); a resting
//    potential other than the reset becomes a constant bias;
//  - a conductance jump w on a channel with reversal E becomes a current jump
//    w (dt/tau_m) (E - v_ref): the driving force is frozen at a reference voltage v_ref;
//  - the excitatory neurons' mean input conductance g (from their weights and a mean input
//    rate) stays in the leak: tau_m dv/dt = (E_rest - v) + g (v_ref - v) + currents, i.e. a
//    faster leak toward a higher resting potential, exact when the conductance is at its mean;
//  - one synaptic current per compartment: inhibition (tau_gi) shares the excitatory current's
//    decay (tau_ge), its weight rescaled so that each spike delivers the same charge;
//  - the inhibitory reversal potential becomes a lower bound of v (v_min), which the
//    conductance model reaches asymptotically;
//  - the hardware step is a whole multiple of the reference step, the smallest for which every
//    delay fits the profile's axon delays; decays are the reference's over that step;
//  - the excitatory timer (a minimum interval between spikes) is a hold-off on programmable
//    neurons, and otherwise approximated by the longest refractory hold the profile allows.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "neuroshard/hw/float_compartment.hpp"
#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

enum class TimerPolicy {
  Automatic,   // HoldOff on programmable neurons, Refractory otherwise
  HoldOff,     // exact: the compartment counts steps since its last spike
  Refractory,  // the refractory hold is stretched toward the timer, up to the profile's limit
  Drop,        // the timer is ignored
};

struct MappingOptions {
  double hw_dt_ms = 0;                            // 0: automatic (see above)
  std::optional<double> v_ref_excitatory_mv{};    // default: midway between rest and the mean threshold
  std::optional<double> v_ref_inhibitory_mv{};
  // The mean input rate behind the mean-conductance leak; default: mid-grey (127.5 / 4 Hz), the
  // centre of the reference's patch-normalised rate coding. 0 switches the correction off.
  std::optional<double> mean_input_rate_hz{};
  bool reversal_floor = true;                     // v_min at the inhibitory reversal potential
  TimerPolicy timer = TimerPolicy::Automatic;
};

struct PopulationMapping {
  double v_ref_mv = 0;                  // where the driving forces are frozen
  double mean_conductance = 0;          // kept in the leak (dimensionless, like g_e)
  double resting_mv = 0;                // relative to reset, with the mean conductance
  double excitatory_drive_mv = 0;       // E_exc - v_ref
  double inhibitory_drive_mv = 0;       // E_inh - v_ref
  double v_min_mv = 0;                  // relative to reset; -inf without a floor
  double v_init_mv = 0;                 // relative to reset, after the floor
  std::int32_t refractory_steps = 0;    // hold count
  std::int32_t holdoff_steps = 0;
};

struct MappingReport {
  double reference_dt_ms = 0, hw_dt_ms = 0;
  std::string time_step_reason;
  double mean_input_rate_hz = 0;
  PopulationMapping excitatory, inhibitory;
  double inhibition_charge_factor = 0;  // (1 - F_ge) / (1 - f_gi): the rescaling of inhibitory weights
  std::string timer;                    // how the excitatory timer is represented
  std::int32_t max_delay_steps = 0;
  std::size_t delays_clipped = 0;       // only when a too-short hw_dt_ms is forced
  std::vector<std::string> notes;
  nlohmann::json to_json() const;
};

// The expert as current-based compartments, in float, at the hardware step: its spec with the
// same populations, projections and monitors, in the same order, and the same input population;
// the neurons are FloatCompartments (voltages in mV from the reset potential), the projections
// go into their "a_in" (weights in mV per step added to u), delays are whole hardware steps.
struct CurrentForm {
  NetworkSpec spec;
  MappingReport report;
};

// `reference` is the expert's spec as ensemble::answering_spec or expert_spec give it (learning
// frozen or not: the form is static); a spec of another shape is refused, naming what is missing.
CurrentForm map_to_current(const NetworkSpec& reference, const ResourceProfile& profile,
                           const MappingOptions& options = {});

}  // namespace neuroshard::hw
