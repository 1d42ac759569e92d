#include "neuroshard/ensemble/input_gain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {

std::vector<float> season_stable_gain(std::span<const std::span<const PlaceImage>> references,
                                      std::span<const PlaceImage> queries, double power, double max_gain) {
  if (max_gain != 0.0 && !(max_gain >= 1.0)) fail_parameter("input gain: max_gain must be 0 (no bound) or >= 1, got {}", max_gain);
  if (references.empty() || queries.empty())
    fail_parameter("input gain: no calibration places to learn it from (references {}, queries {})", references.size(),
                   queries.size());
  constexpr std::size_t kPixels = std::tuple_size_v<PlaceImage>;
  std::vector<double> difference(kPixels, 0.0);
  for (std::size_t r = 0; r < references.size(); ++r) {
    if (references[r].size() != queries.size())
      fail_parameter("input gain: reference traverse {} has {} calibration places, the queries {}", r,
                     references[r].size(), queries.size());
    for (std::size_t p = 0; p < queries.size(); ++p)
      for (std::size_t i = 0; i < kPixels; ++i)
        difference[i] += std::abs(int(references[r][p][i]) - int(queries[p][i]));
  }
  const double pairs = double(references.size() * queries.size());
  std::vector<double> inverse(kPixels);
  double mean = 0;
  for (std::size_t i = 0; i < kPixels; ++i) {
    inverse[i] = std::pow(std::max(difference[i] / pairs, 1.0), -power);
    mean += inverse[i] / double(kPixels);
  }
  if (max_gain > 0.0) {  // few calibration pairs leave some pixels nearly unchanged: bound their weight
    double bounded_mean = 0;
    for (double& v : inverse) {
      v = std::clamp(v / mean, 1.0 / max_gain, max_gain);
      bounded_mean += v / double(kPixels);
    }
    mean = bounded_mean;
  }
  std::vector<float> gain(kPixels);
  for (std::size_t i = 0; i < kPixels; ++i) gain[i] = static_cast<float>(inverse[i] / mean);
  return gain;
}

}  // namespace neuroshard::ensemble
