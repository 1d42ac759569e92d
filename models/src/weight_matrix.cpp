#include "neuroshard/models/weight_matrix.hpp"

#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

Eigen::MatrixXf dense_weights(const SynapseMatrix& matrix) {
  const auto sources = static_cast<Eigen::Index>(matrix.sources()), targets = static_cast<Eigen::Index>(matrix.targets());
  Eigen::MatrixXf dense = Eigen::MatrixXf::Zero(sources, targets);
  const auto weights = matrix.weights();
  std::vector<bool> seen(matrix.sources() * matrix.targets(), false);
  for (std::uint32_t k = 0; k < matrix.size(); ++k) {
    const Index s = matrix.source(k), j = matrix.target(k);
    const std::size_t pair = static_cast<std::size_t>(s) * matrix.targets() + j;
    if (seen[pair])
      fail_parameter("dense_weights: source {} reaches target {} through more than one synapse, so the pair has no "
                     "one weight; read weights() with source(k) and target(k) instead", s, j);
    seen[pair] = true;
    dense(s, j) = weights[k];
  }
  return dense;
}

}  // namespace neuroshard::models
