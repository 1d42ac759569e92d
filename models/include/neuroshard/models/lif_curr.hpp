#pragma once
// Current-based LIF: tau_m dv/dt = (E_rest - v) + R_m (I_syn + I_offset), dI_syn/dt = -I_syn / tau_syn.
// Projections add charge jumps into I_syn (nA). The membrane can be advanced by forward Euler or
// exactly for the input held over the step (exponential integrator).
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/models/integration.hpp"

namespace neuroshard::models {

struct LifCurr {
  static constexpr std::string_view name = "lif_curr";
  static constexpr std::array<std::string_view, 1> ports{"i_syn"};
  static constexpr std::array<std::string_view, 2> variables{"v", "i_syn"};

  struct Parameters {
    double e_rest_mv = -65, v_reset_mv = -65, v_thresh_mv = -50;
    double tau_m_ms = 10, r_m_mohm = 10, tau_syn_ms = 5, i_offset_na = 0;
    double refractory_ms = 2, v_init_mv = -65;
    Integration membrane = Integration::Euler;
    Integration synapse = Integration::Exponential;
  };

  struct Constants {
    float membrane_factor;  // v <- v_inf + (v - v_inf) * membrane_factor
    float e_rest, r_m, i_offset, syn_decay, v_reset, v_thresh;
    std::int32_t refractory_steps;
  };

  struct State {
    AlignedVector<float> v, i_syn;
    AlignedVector<std::int32_t> refractory_left;
  };

  static Constants derive(const Parameters& p, double dt) {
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

  static State initial_state(const Parameters& p, std::size_t n) {
    return {AlignedVector<float>(n, float(p.v_init_mv)), AlignedVector<float>(n, 0.f),
            AlignedVector<std::int32_t>(n, 0)};
  }

  static void integrate(State& s, const Constants& c, const StepContext&) {
    for (std::size_t i = 0; i < s.v.size(); ++i) {
      const std::int32_t left = s.refractory_left[i] > 0 ? s.refractory_left[i] - 1 : 0;
      s.refractory_left[i] = left;
      const float v_inf = c.e_rest + c.r_m * (s.i_syn[i] + c.i_offset);
      const float next = v_inf + (s.v[i] - v_inf) * c.membrane_factor;
      s.v[i] = left > 0 ? s.v[i] : next;
      s.i_syn[i] *= c.syn_decay;
    }
  }

  static void threshold(State& s, const Constants& c, const StepContext&, std::vector<Index>& spikes) {
    for (std::size_t i = 0; i < s.v.size(); ++i)
      if (s.v[i] > c.v_thresh && s.refractory_left[i] == 0) spikes.push_back(static_cast<Index>(i));
  }

  static void reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
    for (Index i : spiked) {
      s.v[i] = c.v_reset;
      s.refractory_left[i] = c.refractory_steps;
    }
  }

  static float* port(State& s, std::size_t) { return s.i_syn.data(); }
  static double read(const State& s, std::size_t variable, Index i) { return variable == 0 ? s.v[i] : s.i_syn[i]; }
};

static_assert(NeuronModel<LifCurr>);

}  // namespace neuroshard::models
