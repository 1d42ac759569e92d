#include "neuroshard/core/synapse_matrix.hpp"

#include <algorithm>

#include "neuroshard/core/error.hpp"

namespace neuroshard {

SynapseMatrix::SynapseMatrix(std::size_t sources, std::size_t targets, std::span<const Synapse> synapses)
    : sources_(sources), targets_(targets) {
  if (synapses.size() >= UINT32_MAX) fail_parameter("synapse count must be < 2^32, got {}", synapses.size());
  for (const Synapse& s : synapses) {
    if (s.source >= sources) fail_parameter("synapse source {} out of range, expected < {}", s.source, sources);
    if (s.target >= targets) fail_parameter("synapse target {} out of range, expected < {}", s.target, targets);
    max_delay_ = std::max<Step>(max_delay_, s.delay_steps);
  }
  // Counting sort by (source, delay), stable so that targets keep their given order inside a group.
  group_offset_.assign(sources * stride() + 1, 0);
  for (const Synapse& s : synapses) ++group_offset_[group_of(s.source, s.delay_steps) + 1];
  for (std::size_t g = 1; g < group_offset_.size(); ++g) group_offset_[g] += group_offset_[g - 1];
  std::vector<std::uint32_t> cursor(group_offset_.begin(), group_offset_.end() - 1);
  const std::size_t n = synapses.size();
  target_.resize(n);
  source_.resize(n);
  delay_.resize(n);
  weight_.resize(n);
  for (const Synapse& s : synapses) {
    const std::uint32_t k = cursor[group_of(s.source, s.delay_steps)]++;
    target_[k] = s.target;
    source_[k] = s.source;
    delay_[k] = s.delay_steps;
    weight_[k] = s.weight;
  }
  // Column view: synapse ids per target, in increasing source order.
  column_offset_.assign(targets + 1, 0);
  for (Index t : target_) ++column_offset_[t + 1];
  for (std::size_t t = 1; t < column_offset_.size(); ++t) column_offset_[t] += column_offset_[t - 1];
  column_synapse_.resize(n);
  std::vector<std::uint32_t> column_cursor(column_offset_.begin(), column_offset_.end() - 1);
  for (std::uint32_t k = 0; k < n; ++k) column_synapse_[column_cursor[target_[k]]++] = k;
  // The count alone does not make rows whole: duplicate pairs can fill in for a short row.
  dense_rows_ = n == sources * targets;
  for (std::uint32_t k = 0; dense_rows_ && k < n; ++k)
    dense_rows_ = source_[k] == k / targets && target_[k] == k % targets;
}

}  // namespace neuroshard
