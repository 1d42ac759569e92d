// The adaptive conductance LIF's phase functions, compiled with the library's flags.
#include "neuroshard/models/lif_cond_adaptive.hpp"

#include <algorithm>
#include <cmath>

namespace neuroshard::models {

// The fused pass, written out over plain __restrict pointers so that the vectoriser sees that the
// arrays do not overlap. Its first six lines are the other conductance model's too: through a
// lambda, or a shared helper given the pointers or the elements, GCC 12 left the loop scalar.
// Returns whether any neuron fired.
bool LifCondAdaptive::integrate_and_test(const Constants& c, std::size_t n, float theta_gain,
                                         const float* __restrict theta, float* __restrict v, float* __restrict ge,
                                         float* __restrict gi, std::int32_t* __restrict refractory_left,
                                         std::int32_t* __restrict since, std::int32_t* __restrict fired) {
  std::int32_t any = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t left = count_down(refractory_left[i]);
    refractory_left[i] = left;
    const float v_next = membrane_step(c.membrane, v[i], ge[i], gi[i], left);
    v[i] = v_next;
    ge[i] *= c.membrane.ge_decay;
    gi[i] *= c.membrane.gi_decay;
    const std::int32_t steps_since = since[i] + (since[i] < kSinceCap ? 1 : 0);
    since[i] = steps_since;
    const std::int32_t fires = static_cast<std::int32_t>(v_next > theta[i] * theta_gain + c.threshold_base) &
                               static_cast<std::int32_t>(steps_since > c.timer_steps) &
                               static_cast<std::int32_t>(left == 0);
    fired[i] = fires;
    any |= fires;
  }
  return any != 0;
}

void LifCondAdaptive::fold_theta_gain(State& s) {
  for (float& t : s.theta_scaled) t = static_cast<float>(t * s.theta_gain);
  s.theta_gain = 1.0;
}

LifCondAdaptive::Constants LifCondAdaptive::derive(const Parameters& p, double dt) {
  require_euler_stable("tau_m_ms", p.tau_m_ms, dt);  // the membrane is stepped by forward Euler
  Constants c{};
  c.membrane = {static_cast<float>(dt / p.tau_m_ms), float(p.e_rest_mv), float(p.e_exc_mv), float(p.e_inh_mv),
                float(decay_factor(p.conductances, p.tau_ge_ms, dt, "tau_ge_ms")),
                float(decay_factor(p.conductances, p.tau_gi_ms, dt, "tau_gi_ms"))};
  c.v_reset = float(p.v_reset_mv);
  c.threshold_base = float(p.v_thresh_mv - p.theta_offset_mv);
  c.refractory_steps = duration_steps(p.refractory_ms, dt, "refractory_ms");
  require_positive("timer_rate", p.timer_rate);
  require_non_negative("timer_threshold_ms", p.timer_threshold_ms);
  // The timer counts steps since the last spike up to kSinceCap; a threshold at or beyond it
  // would never be passed again.
  const double timer_steps = std::floor(p.timer_threshold_ms / (p.timer_rate * dt) + 1e-9);
  if (!(timer_steps < kSinceCap))
    fail_parameter("timer_threshold_ms = {} at timer_rate {} is {} steps of {} ms, expected fewer than {}",
                   p.timer_threshold_ms, p.timer_rate, timer_steps, dt, kSinceCap);
  c.timer_steps = static_cast<std::int32_t>(timer_steps);
  c.theta_decay = decay_factor(Integration::Euler, p.tau_theta_ms, dt, "tau_theta_ms");
  require_non_negative("theta_plus_mv", p.theta_plus_mv);
  c.theta_plus = p.theta_plus_mv;
  return c;
}

LifCondAdaptive::State LifCondAdaptive::initial_state(const Parameters& p, std::size_t n) {
  State s;
  s.v.assign(n, float(p.v_init_mv));
  s.ge.assign(n, 0.f);
  s.gi.assign(n, 0.f);
  s.theta_scaled.assign(n, float(p.theta_init_mv));
  s.refractory_left.assign(n, 0);
  s.since_spike.assign(n, 0);
  s.fired.assign(n, 0);
  return s;
}

void LifCondAdaptive::integrate(State& s, const Constants& c, const StepContext& ctx) {
  if (ctx.learning) {
    s.theta_gain *= c.theta_decay;
    if (s.theta_gain < 0.5) fold_theta_gain(s);
  }
  s.any_fired = integrate_and_test(c, s.v.size(), static_cast<float>(s.theta_gain), s.theta_scaled.data(),
                                   s.v.data(), s.ge.data(), s.gi.data(), s.refractory_left.data(),
                                   s.since_spike.data(), s.fired.data());
}

void LifCondAdaptive::threshold(State& s, const Constants&, const StepContext&, std::vector<Index>& spikes) {
  if (s.any_fired) collect_fired(s.fired, spikes);
}

void LifCondAdaptive::reset(State& s, const Constants& c, const StepContext& ctx, std::span<const Index> spiked) {
  const float theta_step = static_cast<float>(c.theta_plus / s.theta_gain);
  for (Index i : spiked) {
    s.v[i] = c.v_reset;
    s.since_spike[i] = 0;
    s.refractory_left[i] = c.refractory_steps;
    if (ctx.learning) s.theta_scaled[i] += theta_step;
  }
}

bool LifCondAdaptive::quiet(const State& s, const Constants& c, const StepContext& ctx, Step steps) {
  if (!conductances_quiet(s.v.size(), s.ge.data(), s.gi.data())) return false;
  const double decay = ctx.learning ? std::pow(c.theta_decay, static_cast<double>(steps)) : 1.0;
  const auto gain_now = static_cast<float>(s.theta_gain), gain_end = static_cast<float>(s.theta_gain * decay);
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    const float lowest_theta = std::min(s.theta_scaled[i] * gain_now, s.theta_scaled[i] * gain_end);
    if (!stays_below(s.v[i], c.membrane.e_rest, lowest_theta + c.threshold_base)) return false;
  }
  return true;
}

void LifCondAdaptive::relax(State& s, const Constants& c, const StepContext& ctx, Step steps) {
  relax_conductance_membrane(c.membrane, s.v.size(), s.v.data(), s.ge.data(), s.gi.data(), s.refractory_left.data(),
                             steps);
  for (auto& since : s.since_spike) since = static_cast<std::int32_t>(std::min<Step>(Step{since} + steps, kSinceCap));
  s.any_fired = false;
  if (ctx.learning) {
    s.theta_gain *= std::pow(c.theta_decay, static_cast<double>(steps));
    if (s.theta_gain < 0.5) fold_theta_gain(s);
  }
}

}  // namespace neuroshard::models
