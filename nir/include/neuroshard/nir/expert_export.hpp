#pragma once
// A trained expert, learning frozen, as a NIR graph: its current-based form (the spec of
// hw::map_to_current's CurrentForm: FloatCompartments at the hardware step) written with NIR's
// CubaLIF, whose forward-Euler step at the form's step dt is FloatCompartment's:
//   input -> [Delay, one per input] -> Linear (input weights) -> exc (CubaLIF)
//   exc -> Linear (one to one) -> inh (CubaLIF) -> Linear (all but self) -> exc;  exc -> output
// With tau_syn = dt / du, tau_mem = dt / dv, w_in = 1 / du, R = 1 / dv, v_leak = bias / dv and
// weights in mV per step, NIR's I is the compartment's u, and
//   I <- I (1 - du) + a,  v <- v (1 - dv) + bias + I (the I of the step's start), spike if v > threshold
// is the compartment's update, NIR's v measured from the compartment's initial potential (NIR
// starts at 0). The refractory hold cannot be written: an inhibitory neuron's is approximated by a
// reset below 0 by the charge one spike of its excitatory partner brings during the hold (without
// it, each excitatory spike makes its partner fire every other step). Not kept (docs/nir.md): the
// excitatory neurons' hold, the minimum interval between spikes, the floor v_min, a non-zero
// initial u, per-synapse delays (refused unless dropped), and one step of the inhibition's
// latency, NIR running the edge that closes the exc -> inh -> exc cycle one step late.
#include <filesystem>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/nir/export.hpp"

namespace neuroshard::nir {

struct ExpertExport {
  NetworkSpec spec;                // NIR models, in ms (Schedule::ByPopulation)
  std::vector<std::string> lost;   // what the graph does not keep, one sentence each
};

// `current` below is the spec of an expert's current form (hw::CurrentForm::spec): populations
// "input", "exc" and "inh" (hw::FloatCompartment), a Dense "input" -> "exc", a OneToOne
// "exc" -> "inh" and an AllToAllButSelf "inh" -> "exc", all into "a_in". A spec of another shape
// is a NirError naming what is missing.

// The current form without what a NIR graph cannot hold (no refractory hold, no minimum interval,
// no floor, u starting at 0): the network its exported graph is exactly, to measure what is lost.
NetworkSpec nir_expressible(NetworkSpec current);

ExpertExport current_expert_spec(const NetworkSpec& current);
// Writes the graph; returns what it does not keep. Per-synapse input delays are a NirError unless
// options.drop_delays.
std::vector<std::string> write_expert_nir(const NetworkSpec& current, const std::filesystem::path& file,
                                          const ExportOptions& options = {});

}  // namespace neuroshard::nir
