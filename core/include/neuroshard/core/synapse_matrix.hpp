#pragma once
// Compressed synapse storage for projections with per-synapse weights and delays.
// Rows (one per source neuron) are sorted by delay, then target, so that the synapses of one
// source that arrive at one step are one contiguous range: delivery walks contiguous weights.
// A column view (synapse ids per target) serves post-synaptic plasticity and normalisation.
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/spike_history.hpp"
#include "neuroshard/core/time.hpp"

namespace neuroshard {

struct Synapse {
  Index source;
  Index target;
  float weight;
  std::uint16_t delay_steps;
};

class SynapseMatrix {
 public:
  SynapseMatrix() = default;
  // Builds from a list in any order. Duplicate (source, target) pairs are kept as separate synapses.
  SynapseMatrix(std::size_t sources, std::size_t targets, std::span<const Synapse> synapses);

  std::size_t sources() const { return sources_; }
  std::size_t targets() const { return targets_; }
  std::size_t size() const { return target_.size(); }
  Step max_delay_steps() const { return max_delay_; }

  // A delay group is the synapses of one source with one delay (they arrive together); its id is
  // group_index(source, delay), in [0, groups()).
  std::size_t groups() const { return sources_ * stride(); }
  std::size_t group_index(Index source, Step delay) const { return group_of(source, delay); }
  std::size_t group_of_synapse(std::uint32_t k) const { return group_of(source_[k], delay_[k]); }
  // The first synapse of group g, which is also the end of group g - 1 (g <= groups()).
  std::uint32_t group_boundary(std::size_t g) const { return group_offset_[g]; }

  // Synapses of `source` whose delay is `delay` steps: [first, last).
  std::uint32_t group_begin(Index source, Step delay) const { return group_offset_[group_of(source, delay)]; }
  std::uint32_t group_end(Index source, Step delay) const { return group_offset_[group_of(source, delay) + 1]; }
  std::uint32_t row_begin(Index source) const { return group_begin(source, 0); }
  std::uint32_t row_end(Index source) const { return group_offset_[group_of(source, 0) + stride()]; }
  // The max_delay + 2 group boundaries of `source`: delay d is [offsets[d], offsets[d + 1]).
  std::span<const std::uint32_t> group_offsets(Index source) const {
    return {group_offset_.data() + group_of(source, 0), stride() + 1};
  }

  // Every source reaches every target once and each row lists them in target order: synapse k is
  // source k / targets() onto target k % targets() (a dense matrix, row-major).
  bool dense_rows() const { return dense_rows_; }

  // Synapse ids ending on `target`, ordered by source; the columns lie one after another, `target`'s
  // from position column_begin(target) on.
  std::uint32_t column_begin(Index target) const { return column_offset_[target]; }
  std::span<const std::uint32_t> column(Index target) const {
    return {column_synapse_.data() + column_offset_[target], column_synapse_.data() + column_offset_[target + 1]};
  }

  Index target(std::uint32_t k) const { return target_[k]; }
  Index source(std::uint32_t k) const { return source_[k]; }
  std::uint16_t delay(std::uint32_t k) const { return delay_[k]; }
  std::span<float> weights() { return weight_; }
  std::span<const float> weights() const { return weight_; }
  std::span<const Index> target_ids() const { return target_; }
  std::span<const std::uint16_t> delays() const { return delay_; }

 private:
  std::size_t stride() const { return static_cast<std::size_t>(max_delay_) + 1; }
  std::size_t group_of(Index source, Step delay) const {
    return static_cast<std::size_t>(source) * stride() + static_cast<std::size_t>(delay);
  }

  std::size_t sources_ = 0, targets_ = 0;
  Step max_delay_ = 0;
  std::vector<std::uint32_t> group_offset_;  // sources * (max_delay + 1) + 1
  std::vector<Index> target_;
  std::vector<Index> source_;
  std::vector<std::uint16_t> delay_;
  AlignedVector<float> weight_;
  std::vector<std::uint32_t> column_offset_;  // targets + 1
  std::vector<std::uint32_t> column_synapse_;
  bool dense_rows_ = false;
};

}  // namespace neuroshard
