#pragma once
// Optimal one-dimensional k-means: replaces a set of integer values by at most k levels so that
// the sum of squared differences is minimal (dynamic programming over the sorted values). Used
// when a core has fewer threshold configurations than its neurons have distinct thresholds.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace neuroshard::hw {

// The level of every input value (same order); each level is the rounded mean of its cluster.
std::vector<std::int32_t> cluster_levels(std::span<const std::int32_t> values, std::size_t k);

// Number of distinct values.
std::size_t distinct_count(std::span<const std::int32_t> values);

}  // namespace neuroshard::hw
