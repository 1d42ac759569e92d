#include "neuroshard/ensemble/sad.hpp"

#include "neuroshard/core/simulator.hpp"

namespace neuroshard::ensemble {

namespace {
constexpr std::size_t kPixels = std::tuple_size_v<PlaceImage>;
}  // namespace

std::uint32_t sum_of_absolute_differences(const PlaceImage& a, const PlaceImage& b) {
  // Written as a plain reduction over widened values: compilers turn it into packed
  // absolute-difference sums (psadbw on x86).
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < kPixels; ++i) {
    const int difference = static_cast<int>(a[i]) - static_cast<int>(b[i]);
    sum += static_cast<std::uint32_t>(difference < 0 ? -difference : difference);
  }
  return sum;
}

Eigen::MatrixXd sad_scores(const std::vector<PlaceImage>& references, const std::vector<PlaceImage>& queries,
                           unsigned threads) {
  const auto query_count = static_cast<Eigen::Index>(queries.size());
  const auto reference_count = static_cast<Eigen::Index>(references.size());
  // Row-major while filling, so that each worker writes one contiguous row.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> scores(query_count, reference_count);
  constexpr double kScale = 1.0 / static_cast<double>(kPixels);
  parallel_for(queries.size(), threads, [&](std::size_t q) {
    double* row = scores.data() + static_cast<Eigen::Index>(q) * reference_count;
    for (std::size_t p = 0; p < references.size(); ++p) {
      row[p] = -static_cast<double>(sum_of_absolute_differences(queries[q], references[p])) * kScale;
    }
  });
  return scores;
}

}  // namespace neuroshard::ensemble
