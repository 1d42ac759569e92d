#pragma once
// A NIR graph as a network the engine runs with the conventions of NIR's reference simulation
// (docs/nir.md). Input nodes become spike sources (SpikeListSource, without spikes until an input
// is given: run.hpp), LIF, IF, CubaLIF and LI nodes neuron populations of the NIR models
// (models/nir_neurons.hpp), Output nodes NirReadout populations. Each chain of Linear, Affine,
// Scale and Delay nodes from a source to a neuron or Output node becomes projections (Dense
// weights, one per delay in steps; graded ones from LI nodes) and a constant bias of the target
// (or, for a bias that arrives late, a projection from an always-on source "bias:<Affine node>").
// Populations are listed in the graph's same-step order and run with Schedule::ByPopulation, an
// edge that closes a cycle taking one step more. Spiking populations get a spike monitor, Output
// ones a monitor of "u".
#include <filesystem>
#include <string_view>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/nir/graph.hpp"

namespace neuroshard::nir {

// dt: the time step in the graph's time unit; `time_unit_ms`: that unit (seconds for the files of
// the common exporters). Unsupported nodes are a NirError naming the node and its type.
NetworkSpec lower(const Graph& graph, double dt, double time_unit_ms = 1000.0);
NetworkSpec load_nir(const std::filesystem::path& file, double dt, double time_unit_ms = 1000.0);

// The partition step in ms for dt graph units, chosen so that dividing it by the unit gives dt
// back exactly (the models' factors then equal the reference's bit for bit).
double step_ms(double dt, double time_unit_ms);

}  // namespace neuroshard::nir
