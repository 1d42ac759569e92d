#pragma once
// The rates of rate-coded input populations (Poisson spike trains, their expected drive): one
// checked assignment so that every source model refuses a wrong count or a negative rate alike.
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

// rates = values, after checking one value per source and none negative (or NaN); `what` names
// the population's model in the error.
inline void assign_rates(std::vector<float>& rates, std::span<const float> values, std::string_view what) {
  if (values.size() != rates.size())
    fail_parameter("{} rates: got {} values, expected {} (one per source)", what, values.size(), rates.size());
  for (float r : values)
    if (!(r >= 0.f)) fail_parameter("{} rate must be >= 0 Hz, got {}", what, r);
  rates.assign(values.begin(), values.end());
}

}  // namespace neuroshard::models
