#include "neuroshard/ensemble/expert_placement.hpp"

#include <algorithm>
#include <cmath>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {

std::vector<int> place_experts(std::span<const double> work, int ranks) {
  if (ranks < 1) fail_parameter("placing experts: {} ranks, expected at least 1", ranks);
  double total = 0.0;
  for (std::size_t i = 0; i < work.size(); ++i) {
    if (!(work[i] > 0.0) || !std::isfinite(work[i]))
      fail_parameter("placing experts: expert {} has work {}, expected a positive number", i, work[i]);
    total += work[i];
  }
  std::vector<int> rank(work.size(), 0);
  double before = 0.0;
  for (std::size_t i = 0; i < work.size(); ++i) {
    const double middle = before + 0.5 * work[i];
    rank[i] = std::clamp(static_cast<int>(std::floor(middle / total * ranks)), 0, ranks - 1);
    before += work[i];
  }
  return rank;
}

}  // namespace neuroshard::ensemble
