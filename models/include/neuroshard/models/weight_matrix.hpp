#pragma once
// The weights of a projection as a sources x targets matrix. A SynapseMatrix keeps each source's
// synapses ordered by delay (then target), so reading weights()[k] as a row-major matrix scrambles
// them whenever delays differ; synapse k's place is (source(k), target(k)).
#include <Eigen/Core>

#include "neuroshard/core/synapse_matrix.hpp"

namespace neuroshard::models {

// Entry (s, j) is the weight of the synapse from source s to target j, 0 where there is none
// (the layout Dense takes). Throws ParameterError if a pair has two synapses: it has no one weight.
Eigen::MatrixXf dense_weights(const SynapseMatrix& matrix);

}  // namespace neuroshard::models
