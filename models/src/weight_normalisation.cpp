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

namespace {
void add_row(double* __restrict sums, const float* __restrict row, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) sums[j] += row[j];
}
void scale_row(float* __restrict row, const double* __restrict scale, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) row[j] = static_cast<float>(row[j] * scale[j]);
}
// Sums become factors; a neuron with no input weight has nothing to scale.
void finish_scales(std::vector<double>& scale, double total) {
  for (double& s : scale) s = s <= 0.0 ? 1.0 : total / s;
}
}  // namespace

// One pass over the weights in storage order (rows by source) instead of one column at a time:
// each target still receives its terms in increasing source order, as incoming_sum adds them, so
// the sums are the same numbers, read contiguously.
void normalise_incoming(SynapseMatrix& matrix, double total) {
  require_positive("normalisation total", total);
  const auto w = matrix.weights();
  const auto target = matrix.target_ids();
  const std::size_t n = matrix.targets();
  std::vector<double> scale(n, 0.0);
  if (matrix.dense_rows()) {  // target k % n: the same sums and products, row by row, vectorised
    for (std::size_t row = 0; row < w.size(); row += n) add_row(scale.data(), w.data() + row, n);
    finish_scales(scale, total);
    for (std::size_t row = 0; row < w.size(); row += n) scale_row(w.data() + row, scale.data(), n);
    return;
  }
  for (std::size_t k = 0; k < w.size(); ++k) scale[target[k]] += w[k];
  finish_scales(scale, total);
  for (std::size_t k = 0; k < w.size(); ++k) w[k] = static_cast<float>(w[k] * scale[target[k]]);
}

}  // namespace neuroshard::models
