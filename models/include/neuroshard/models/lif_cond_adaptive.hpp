#pragma once
// Conductance-based LIF with the reference's excitatory extras: an adaptive threshold theta
// (v > v_thresh + theta - theta_offset), a timer that must exceed timer_threshold since the last
// spike, and a refractory period that freezes v. Theta grows by theta_plus per spike and decays
// with tau_theta while learning; it is frozen otherwise.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/core/spike_collection.hpp"
#include "neuroshard/models/conductance_membrane.hpp"
#include "neuroshard/models/integration.hpp"

namespace neuroshard::models {

struct LifCondAdaptive {
  static constexpr std::string_view name = "lif_cond_adaptive";
  static constexpr std::array<std::string_view, 2> ports{"ge", "gi"};
  static constexpr std::array<std::string_view, 5> variables{"v", "ge", "gi", "theta", "timer"};

  struct Parameters {
    double e_rest_mv = -65, v_reset_mv = -65, v_thresh_mv = -52, theta_offset_mv = 20;
    double e_exc_mv = 0, e_inh_mv = -100;
    double tau_m_ms = 100, tau_ge_ms = 1.0, tau_gi_ms = 0.5;
    double refractory_ms = 5, v_init_mv = -105;
    double theta_init_mv = 20, theta_plus_mv = 0.05, tau_theta_ms = 1e7;
    double timer_rate = 0.1, timer_threshold_ms = 5;  // timer grows timer_rate ms per ms
    Integration conductances = Integration::Euler;
  };

  struct Constants {
    ConductanceMembraneConstants membrane;
    float v_reset, threshold_base;  // v_thresh - theta_offset
    std::int32_t refractory_steps, timer_steps;  // spiking needs steps since last spike > timer_steps
    double theta_decay;                          // per-step factor while learning
    double theta_plus;
  };

  // Theta is stored as theta_scaled * theta_gain: the per-step decay of every neuron is one scalar
  // multiplication (exactly the Euler factor), which float state could not resolve per neuron.
  struct State {
    AlignedVector<float> v, ge, gi, theta_scaled;
    AlignedVector<std::int32_t> refractory_left, since_spike;
    AlignedVector<std::int32_t> fired;  // the threshold tests of the last integrate (0 or 1) ...
    bool any_fired = false;             // ... and whether any of them passed
    double theta_gain = 1.0;

    double theta(Index i) const { return theta_scaled[i] * theta_gain; }
    void set_theta(Index i, double value) { theta_scaled[i] = static_cast<float>(value / theta_gain); }
  };

  static Constants derive(const Parameters& p, double dt) {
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

  static State initial_state(const Parameters& p, std::size_t n) {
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

  // Integrates and tests the thresholds in one pass (with theta's gain of this step); threshold()
  // lists what the test found.
  static void integrate(State& s, const Constants& c, const StepContext& ctx) {
    if (ctx.learning) {
      s.theta_gain *= c.theta_decay;
      if (s.theta_gain < 0.5) fold_theta_gain(s);
    }
    s.any_fired = integrate_and_test(c, s.v.size(), static_cast<float>(s.theta_gain), s.theta_scaled.data(),
                                     s.v.data(), s.ge.data(), s.gi.data(), s.refractory_left.data(),
                                     s.since_spike.data(), s.fired.data());
  }

  static void threshold(State& s, const Constants&, const StepContext&, std::vector<Index>& spikes) {
    if (s.any_fired) collect_fired(s.fired, spikes);
  }

  static void reset(State& s, const Constants& c, const StepContext& ctx, std::span<const Index> spiked) {
    const float theta_step = static_cast<float>(c.theta_plus / s.theta_gain);
    for (Index i : spiked) {
      s.v[i] = c.v_reset;
      s.since_spike[i] = 0;
      s.refractory_left[i] = c.refractory_steps;
      if (ctx.learning) s.theta_scaled[i] += theta_step;
    }
  }

  // Quiet when no neuron can reach its threshold as it relaxes, whatever its timer: theta only
  // decays towards zero while relaxing, so its lowest value over the stretch is at one end.
  static bool quiet(const State& s, const Constants& c, const StepContext& ctx, Step steps) {
    if (!conductances_quiet(s.v.size(), s.ge.data(), s.gi.data())) return false;
    const double decay = ctx.learning ? std::pow(c.theta_decay, static_cast<double>(steps)) : 1.0;
    const auto gain_now = static_cast<float>(s.theta_gain), gain_end = static_cast<float>(s.theta_gain * decay);
    for (std::size_t i = 0; i < s.v.size(); ++i) {
      const float lowest_theta = std::min(s.theta_scaled[i] * gain_now, s.theta_scaled[i] * gain_end);
      if (!stays_below(s.v[i], c.membrane.e_rest, lowest_theta + c.threshold_base)) return false;
    }
    return true;
  }
  static void relax(State& s, const Constants& c, const StepContext& ctx, Step steps) {
    relax_conductance_membrane(c.membrane, s.v.size(), s.v.data(), s.ge.data(), s.gi.data(), s.refractory_left.data(),
                               steps);
    for (auto& since : s.since_spike) since = static_cast<std::int32_t>(std::min<Step>(Step{since} + steps, kSinceCap));
    s.any_fired = false;
    if (ctx.learning) {
      s.theta_gain *= std::pow(c.theta_decay, static_cast<double>(steps));
      if (s.theta_gain < 0.5) fold_theta_gain(s);
    }
  }

  static float* port(State& s, std::size_t port) { return port == 0 ? s.ge.data() : s.gi.data(); }

  static double read(const State& s, std::size_t variable, Index i) {
    switch (variable) {
      case 0: return s.v[i];
      case 1: return s.ge[i];
      case 2: return s.gi[i];
      case 3: return s.theta(i);
      default: return s.since_spike[i];
    }
  }

 private:
  static constexpr std::int32_t kSinceCap = 1 << 30;  // steps since the last spike stop counting here

  // The fused pass, written out over plain __restrict pointers so that the vectoriser sees that the
  // arrays do not overlap. Its first six lines are the other conductance model's too: through a
  // lambda, or a shared helper given the pointers or the elements, GCC 12 left the loop scalar.
  // Returns whether any neuron fired.
  static bool integrate_and_test(const Constants& c, std::size_t n, float theta_gain, const float* __restrict theta,
                                 float* __restrict v, float* __restrict ge, float* __restrict gi,
                                 std::int32_t* __restrict refractory_left, std::int32_t* __restrict since,
                                 std::int32_t* __restrict fired) {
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

  static void fold_theta_gain(State& s) {
    for (float& t : s.theta_scaled) t = static_cast<float>(t * s.theta_gain);
    s.theta_gain = 1.0;
  }
};

static_assert(RelaxableModel<LifCondAdaptive>);

}  // namespace neuroshard::models
