// The conductance LIF's phase functions, compiled with the library's flags.
#include "neuroshard/models/lif_cond.hpp"

#include <algorithm>

namespace neuroshard::models {

// The fused pass, written out over plain __restrict pointers so that the vectoriser sees that the
// arrays do not overlap. Its first six lines are the other conductance model's too: through a
// lambda, or a shared helper given the pointers or the elements, GCC 12 left the loop scalar.
// Returns whether any neuron fired.
bool LifCond::integrate_and_test(const Constants& c, std::size_t n, float* __restrict v, float* __restrict ge,
                                 float* __restrict gi, std::int32_t* __restrict refractory_left,
                                 std::int32_t* __restrict fired) {
  std::int32_t any = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t left = count_down(refractory_left[i]);
    refractory_left[i] = left;
    const float v_next = membrane_step(c.membrane, v[i], ge[i], gi[i], left);
    v[i] = v_next;
    ge[i] *= c.membrane.ge_decay;
    gi[i] *= c.membrane.gi_decay;
    const std::int32_t fires = static_cast<std::int32_t>(v_next > c.v_thresh) & static_cast<std::int32_t>(left == 0);
    fired[i] = fires;
    any |= fires;
  }
  return any != 0;
}

LifCond::Constants LifCond::derive(const Parameters& p, double dt) {
  require_euler_stable("tau_m_ms", p.tau_m_ms, dt);  // the membrane is stepped by forward Euler
  return {{static_cast<float>(dt / p.tau_m_ms), float(p.e_rest_mv), float(p.e_exc_mv), float(p.e_inh_mv),
           float(decay_factor(p.conductances, p.tau_ge_ms, dt, "tau_ge_ms")),
           float(decay_factor(p.conductances, p.tau_gi_ms, dt, "tau_gi_ms"))},
          float(p.v_reset_mv),
          float(p.v_thresh_mv),
          duration_steps(p.refractory_ms, dt, "refractory_ms")};
}

LifCond::State LifCond::initial_state(const Parameters& p, std::size_t n) {
  return {AlignedVector<float>(n, float(p.v_init_mv)), AlignedVector<float>(n, 0.f), AlignedVector<float>(n, 0.f),
          AlignedVector<std::int32_t>(n, 0), AlignedVector<std::int32_t>(n, 0)};
}

void LifCond::integrate(State& s, const Constants& c, const StepContext&) {
  s.any_fired = integrate_and_test(c, s.v.size(), s.v.data(), s.ge.data(), s.gi.data(), s.refractory_left.data(),
                                   s.fired.data());
}

void LifCond::threshold(State& s, const Constants&, const StepContext&, std::vector<Index>& spikes) {
  if (s.any_fired) collect_fired(s.fired, spikes);
}

void LifCond::reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
  for (Index i : spiked) {
    s.v[i] = c.v_reset;
    s.refractory_left[i] = c.refractory_steps;
  }
}

bool LifCond::quiet(const State& s, const Constants& c, const StepContext&, Step) {
  if (!conductances_quiet(s.v.size(), s.ge.data(), s.gi.data())) return false;
  return std::all_of(s.v.begin(), s.v.end(), [&](float v) { return stays_below(v, c.membrane.e_rest, c.v_thresh); });
}

void LifCond::relax(State& s, const Constants& c, const StepContext&, Step steps) {
  relax_conductance_membrane(c.membrane, s.v.size(), s.v.data(), s.ge.data(), s.gi.data(), s.refractory_left.data(),
                             steps);
  s.any_fired = false;
}

}  // namespace neuroshard::models
