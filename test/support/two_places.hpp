#pragma once
// Two clearly different place images for tests that train an expert: the left half bright and
// the rest dark, and the other way round.
#include <vector>

#include "neuroshard/ensemble/preprocess.hpp"

namespace neuroshard::test_support {

inline std::vector<ensemble::PlaceImage> bright_half_images() {
  using ensemble::kPlaceSide;
  std::vector<ensemble::PlaceImage> images(2, ensemble::PlaceImage{});
  for (int r = 0; r < kPlaceSide; ++r)
    for (int c = 0; c < kPlaceSide; ++c) {
      images[0][static_cast<std::size_t>(r * kPlaceSide + c)] = c < kPlaceSide / 2 ? 255 : 0;
      images[1][static_cast<std::size_t>(r * kPlaceSide + c)] = c < kPlaceSide / 2 ? 0 : 255;
    }
  return images;
}

}  // namespace neuroshard::test_support
