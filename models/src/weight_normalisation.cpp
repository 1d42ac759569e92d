#include "neuroshard/models/weight_normalisation.hpp"

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

double incoming_sum(const SynapseMatrix& matrix, Index target) {
  double sum = 0.0;
  const auto w = matrix.weights();
  for (std::uint32_t k : matrix.column(target)) sum += w[k];
  return sum;
}

void normalise_incoming(SynapseMatrix& matrix, double total) {
  require_positive("normalisation total", total);
  auto w = matrix.weights();
  for (Index j = 0; j < matrix.targets(); ++j) {
    const double sum = incoming_sum(matrix, j);
    if (sum <= 0.0) continue;  // a neuron with no input weight has nothing to scale
    const double scale = total / sum;
    for (std::uint32_t k : matrix.column(j)) w[k] = static_cast<float>(w[k] * scale);
  }
}

}  // namespace neuroshard::models
