#include "neuroshard/models/weight_normalisation.hpp"

#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

double incoming_sum(const SynapseMatrix& matrix, Index target) {
  double sum = 0.0;
  const auto w = matrix.weights();
  for (std::uint32_t k : matrix.column(target)) sum += w[k];
  return sum;
}

// One pass over the weights in storage order (rows by source) instead of one column at a time:
// each target still receives its terms in increasing source order, as incoming_sum adds them, so
// the sums are the same numbers, read contiguously.
void normalise_incoming(SynapseMatrix& matrix, double total) {
  require_positive("normalisation total", total);
  const auto w = matrix.weights();
  const auto target = matrix.target_ids();
  std::vector<double> scale(matrix.targets(), 0.0);
  for (std::size_t k = 0; k < w.size(); ++k) scale[target[k]] += w[k];
  for (double& s : scale) s = s <= 0.0 ? 1.0 : total / s;  // a neuron with no input weight has nothing to scale
  for (std::size_t k = 0; k < w.size(); ++k) w[k] = static_cast<float>(w[k] * scale[target[k]]);
}

}  // namespace neuroshard::models
