#pragma once
// A per-pixel input gain learned on the calibration block, for the `input_gain = "calibrated"`
// variant: the pixels that change least between the reference and the query traverse at the same
// places (on Nordland the skyline; not the snow-covered ground or the sky) drive the experts most.
// Gain_i = (1 / d_i) / mean_k(1 / d_k), with d_i the mean absolute difference of pixel i between
// the reference and the query images of the calibration places (at least 1), so the gains average
// 1 and the total input rate of an image stays about what it was.
#include <span>
#include <vector>

#include "neuroshard/ensemble/preprocess.hpp"

namespace neuroshard::ensemble {

// `references` holds one or more traverses' images of the calibration places, each the same
// length as `queries` (place i of each is the same place). Throws ParameterError when there are
// no places or the lengths differ.
// With `power`, gain_i is (1 / d_i)^power over the mean of those. A `max_gain` m >= 1 clamps each
// gain to [1 / m, m] before the mean is made 1 again (so the bounds hold to within that rescaling);
// 0 leaves the gains unbounded.
std::vector<float> season_stable_gain(std::span<const std::span<const PlaceImage>> references,
                                      std::span<const PlaceImage> queries, double power = 1.0,
                                      double max_gain = 0.0);

}  // namespace neuroshard::ensemble
