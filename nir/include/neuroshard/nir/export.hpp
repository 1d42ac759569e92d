#pragma once
// A network spec as a NIR graph, for the specs whose models NIR can express (docs/nir.md):
//   sources (spike lists, Poisson)       -> Input
//   NirLif, NirIf, NirCubaLif, NirLi     -> LIF, IF, CubaLIF, LI (a bias of LIF and LI is folded
//                                           into v_leak: (v_leak - v + R(u + b)) = ((v_leak + R b) - v + R u))
//   NirReadout                           -> Output
//   Dense, Sparse, OneToOne, AllToAllButSelf, GradedDense -> Linear (weights (out, in)), learning
//                                           rules dropped (the weights as they are)
//   delays                               -> a Delay before the Linear when every synapse of a source
//                                           has the same delay; per-synapse delays are refused
//                                           unless drop_delays
// A one-to-one projection of weight 1 without delay into an Output is a plain edge. Times are
// written in seconds. Anything else is a NirError naming the population or projection.
#include <filesystem>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/nir/graph.hpp"

namespace neuroshard::nir {

struct ExportOptions {
  bool drop_delays = false;  // write per-synapse delays as none instead of refusing them
};

Graph to_graph(const NetworkSpec& spec, const ExportOptions& options = {});
void write_nir(const NetworkSpec& spec, const std::filesystem::path& file, const ExportOptions& options = {});

}  // namespace neuroshard::nir
