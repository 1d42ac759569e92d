#pragma once
// How a linear decay dx/dt = -x / tau is advanced by one step.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

enum class Integration {
  Euler,        // x *= 1 - dt / tau: forward Euler, what the reference implementation uses; tau > dt
  Exponential,  // x *= exp(-dt / tau): exact for the decay
  // Forward Euler that also takes tau = dt, whose factor 0 makes whatever arrives last one step
  // (a pulse). Euler refuses that tau, which is more often a mistake than meant.
  EulerOrPulse,
};

// Refuses a time constant (named `what`) that forward Euler cannot step with dt: shorter than dt,
// the step would overshoot the fixed point; equal to it, the factor 1 - dt / tau is 0 and the
// variable would drop to its fixed point in one step whatever tau says.
inline void require_euler_stable(std::string_view what, double tau_ms, double dt_ms) {
  require_positive(what, tau_ms);
  if (dt_ms > tau_ms)
    fail_parameter("{} = {} ms is shorter than dt = {} ms: forward Euler would be unstable "
                   "(use Integration::Exponential or a smaller dt)", what, tau_ms, dt_ms);
  if (dt_ms == tau_ms)
    fail_parameter("{} = {} ms equals dt = {} ms: the forward-Euler factor 1 - dt / tau would be 0, so the "
                   "variable would reach its fixed point in one step (use Integration::Exponential or a smaller dt)",
                   what, tau_ms, dt_ms);
}

// Per-step factor of a decay with time constant tau_ms; validates tau (named `what`).
inline double decay_factor(Integration method, double tau_ms, double dt_ms, std::string_view what) {
  require_positive(what, tau_ms);
  if (method == Integration::Exponential) return std::exp(-dt_ms / tau_ms);
  if (method == Integration::EulerOrPulse && tau_ms == dt_ms) return 0.0;  // = 1 - dt / tau
  require_euler_stable(what, tau_ms, dt_ms);
  return 1.0 - dt_ms / tau_ms;
}

// Whole steps of a duration, validated and named; step counts are 32-bit in the models' state.
inline std::int32_t duration_steps(double duration_ms, double dt_ms, std::string_view what,
                                   std::int32_t most = std::numeric_limits<std::int32_t>::max()) {
  require_non_negative(what, duration_ms);
  if (!(duration_ms / dt_ms <= most))
    fail_parameter("{} = {} ms is more than the {} steps of {} ms a neuron can count", what, duration_ms, most, dt_ms);
  return static_cast<std::int32_t>(std::llround(duration_ms / dt_ms));
}

}  // namespace neuroshard::models
