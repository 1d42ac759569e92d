#pragma once
// Per-neuron input-weight normalisation: scales every target's incoming weights so that they sum
// to `total` (the reference does this before every training presentation, total = 78).
#include "neuroshard/core/synapse_matrix.hpp"

namespace neuroshard::models {

void normalise_incoming(SynapseMatrix& matrix, double total);

// Sum of the incoming weights of one target.
double incoming_sum(const SynapseMatrix& matrix, Index target);

}  // namespace neuroshard::models
