#include "neuroshard/hw/threshold_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "neuroshard/core/error.hpp"

namespace neuroshard::hw {

std::size_t distinct_count(std::span<const std::int32_t> values) {
  std::vector<std::int32_t> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
}

std::vector<std::int32_t> cluster_levels(std::span<const std::int32_t> values, std::size_t k) {
  if (k == 0) fail_parameter("cluster_levels: k must be > 0");
  std::map<std::int32_t, double> count;
  for (std::int32_t v : values) count[v] += 1.0;
  std::vector<double> x, w;
  for (auto [value, n] : count) {
    x.push_back(value);
    w.push_back(n);
  }
  const std::size_t n = x.size();
  if (n <= k) return {values.begin(), values.end()};

  // Prefix sums give the squared error of any run [i, j] of sorted distinct values in O(1).
  std::vector<double> sw(n + 1, 0), swx(n + 1, 0), swxx(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    sw[i + 1] = sw[i] + w[i];
    swx[i + 1] = swx[i] + w[i] * x[i];
    swxx[i + 1] = swxx[i] + w[i] * x[i] * x[i];
  }
  const auto sse = [&](std::size_t i, std::size_t j) {  // values i .. j inclusive
    const double W = sw[j + 1] - sw[i], S = swx[j + 1] - swx[i];
    return (swxx[j + 1] - swxx[i]) - S * S / W;
  };
  const double inf = std::numeric_limits<double>::infinity();
  // cost[c][j]: best error of values 0 .. j in c + 1 clusters; start[c][j]: first value of the last cluster.
  std::vector<std::vector<double>> cost(k, std::vector<double>(n, inf));
  std::vector<std::vector<std::size_t>> start(k, std::vector<std::size_t>(n, 0));
  for (std::size_t j = 0; j < n; ++j) cost[0][j] = sse(0, j);
  for (std::size_t c = 1; c < k; ++c)
    for (std::size_t j = c; j < n; ++j)
      for (std::size_t i = c; i <= j; ++i) {
        const double candidate = cost[c - 1][i - 1] + sse(i, j);
        if (candidate < cost[c][j]) {
          cost[c][j] = candidate;
          start[c][j] = i;
        }
      }

  std::map<std::int32_t, std::int32_t> level_of;
  std::size_t j = n - 1;
  for (std::size_t c = k; c-- > 0;) {
    const std::size_t i = c == 0 ? 0 : start[c][j];
    const double mean = (swx[j + 1] - swx[i]) / (sw[j + 1] - sw[i]);
    for (std::size_t t = i; t <= j; ++t) level_of[std::int32_t(x[t])] = std::int32_t(std::llround(mean));
    if (i == 0) break;
    j = i - 1;
  }
  std::vector<std::int32_t> out;
  out.reserve(values.size());
  for (std::int32_t v : values) out.push_back(level_of.at(v));
  return out;
}

}  // namespace neuroshard::hw
