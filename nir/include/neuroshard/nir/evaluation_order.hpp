#pragma once
// The order in which a NIR graph's nodes run within a step, by the conventions of NIR's reference
// simulation (docs/nir.md): a depth-first walk from the Input nodes (names sorted, successors
// sorted by name) marks each edge that leads back to a node still on the walk as delayed (it
// carries the previous step's value); the other edges are then followed in a topological order,
// ties broken by name. Every value thus reaches its successors in the same step except across
// the delayed edges.
#include <string>
#include <vector>

#include "neuroshard/nir/graph.hpp"

namespace neuroshard::nir {

struct EvaluationOrder {
  std::vector<std::string> nodes;  // the order
  std::vector<bool> delayed;       // per edge of the graph, in its order
};

EvaluationOrder same_step_order(const Graph& graph);

}  // namespace neuroshard::nir
