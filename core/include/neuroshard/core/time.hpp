#pragma once
// Simulation time is an integer step counter; milliseconds exist only at the edges of the API.
#include <cmath>
#include <cstdint>

#include "neuroshard/core/error.hpp"

namespace neuroshard {

using Step = std::int64_t;

class TimeGrid {
 public:
  explicit TimeGrid(double dt_ms = 0.1) : dt_ms_(dt_ms) {
    require_positive("dt_ms", dt_ms);
    if (!std::isfinite(dt_ms)) fail_parameter("dt_ms must be finite, got {}", dt_ms);
  }

  double dt_ms() const { return dt_ms_; }

  // Number of whole steps in a duration, rounded to the nearest step (as Brian2 does for delays).
  Step steps(double duration_ms, const char* what = "duration_ms") const {
    if (!(duration_ms >= 0.0)) fail_parameter("{} must be >= 0, got {}", what, duration_ms);
    if (!(duration_ms / dt_ms_ < kMostSteps))
      fail_parameter("{} = {} ms is more than 2^62 steps of {} ms, expected a finite duration", what, duration_ms,
                     dt_ms_);
    return static_cast<Step>(std::llround(duration_ms / dt_ms_));
  }
  double ms(Step steps) const { return static_cast<double>(steps) * dt_ms_; }

 private:
  static constexpr double kMostSteps = 0x1p62;  // far beyond any run, and safe from overflow in step arithmetic
  double dt_ms_;
};

}  // namespace neuroshard
