#pragma once
// Runs a network lowered from a NIR graph on an input raster, with the input and output JSON of
// NIR's reference simulation (docs/nir.md):
//   input  {"dt": 0.001, "steps": 100, "inputs": {"<Input node>": [[0,1,0], ...] (steps x N)
//                                                  or {"events": [[step, index], ...]}}}
//   output {"dt", "steps", "order", "outputs": {"<Output node>": {"counts", "spike_steps"}},
//           "nodes": {"<spiking node>": {"type", "spike_counts", "spike_steps", "v_final"[, "i_final"]}}}
// A spike is the value 1 for one step, so an input value can be 0 or 1 only.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "neuroshard/core/network_spec.hpp"

namespace neuroshard::nir {

// The step of a run: `dt` if given, otherwise the input's "dt"; a NirError if neither is > 0.
double run_step(const nlohmann::json& input, std::optional<double> dt = std::nullopt);

// Gives the spec's Input populations (SpikeListSource) the input's spikes; returns the steps to run.
Step set_inputs(NetworkSpec& spec, const nlohmann::json& input);

// Runs `steps` steps of a spec made by lower() and reports what its monitors saw.
nlohmann::json run(const NetworkSpec& spec, Step steps);

// All of it: reads the graph, lowers it at the input's step (or dt), runs it on the input.
nlohmann::json run_nir(const std::filesystem::path& graph, const nlohmann::json& input,
                       std::optional<double> dt = std::nullopt);

}  // namespace neuroshard::nir
