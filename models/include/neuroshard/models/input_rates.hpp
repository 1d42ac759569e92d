#pragma once
// The rates of rate-coded input populations (Poisson spike trains, their expected drive): one
// checked assignment so that every source model refuses a wrong count or a negative rate alike.
#include <algorithm>
#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

// Refuses a negative, NaN or infinite rate; `what` names the population's model in the error.
inline void require_rate(float rate, std::string_view what) {
  if (!(rate >= 0.f) || !std::isfinite(rate))
    fail_parameter("{} rate must be a finite number >= 0 Hz, got {}", what, rate);
}

// rates = values, after checking one value per source and each a valid rate.
inline void assign_rates(std::vector<float>& rates, std::span<const float> values, std::string_view what) {
  if (values.size() != rates.size())
    fail_parameter("{} rates: got {} values, expected {} (one per source)", what, values.size(), rates.size());
  for (float r : values) require_rate(r, what);
  rates.assign(values.begin(), values.end());
}

// Every rate = rate, after checking it.
inline void assign_all_rates(std::vector<float>& rates, float rate, std::string_view what) {
  require_rate(rate, what);
  std::fill(rates.begin(), rates.end(), rate);
}

}  // namespace neuroshard::models
