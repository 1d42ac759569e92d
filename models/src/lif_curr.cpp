// The current-based LIF's phase functions, compiled with the library's flags.
#include "neuroshard/models/lif_curr.hpp"

namespace neuroshard::models {

LifCurr::Constants LifCurr::derive(const Parameters& p, double dt) {
  require_positive("r_m_mohm", p.r_m_mohm);
  return {float(decay_factor(p.membrane, p.tau_m_ms, dt, "tau_m_ms")),
          float(p.e_rest_mv),
          float(p.r_m_mohm),
          float(p.i_offset_na),
          float(decay_factor(p.synapse, p.tau_syn_ms, dt, "tau_syn_ms")),
          float(p.v_reset_mv),
          float(p.v_thresh_mv),
          duration_steps(p.refractory_ms, dt, "refractory_ms")};
}

LifCurr::State LifCurr::initial_state(const Parameters& p, std::size_t n) {
  return {AlignedVector<float>(n, float(p.v_init_mv)), AlignedVector<float>(n, 0.f), AlignedVector<std::int32_t>(n, 0)};
}

void LifCurr::integrate(State& s, const Constants& c, const StepContext&) {
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    const std::int32_t left = s.refractory_left[i] > 0 ? s.refractory_left[i] - 1 : 0;
    s.refractory_left[i] = left;
    const float v_inf = c.e_rest + c.r_m * (s.i_syn[i] + c.i_offset);
    const float next = v_inf + (s.v[i] - v_inf) * c.membrane_factor;
    s.v[i] = left > 0 ? s.v[i] : next;
    s.i_syn[i] *= c.syn_decay;
  }
}

void LifCurr::threshold(State& s, const Constants& c, const StepContext&, std::vector<Index>& spikes) {
  for (std::size_t i = 0; i < s.v.size(); ++i)
    if (s.v[i] > c.v_thresh && s.refractory_left[i] == 0) spikes.push_back(static_cast<Index>(i));
}

void LifCurr::reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
  for (Index i : spiked) {
    s.v[i] = c.v_reset;
    s.refractory_left[i] = c.refractory_steps;
  }
}

}  // namespace neuroshard::models
