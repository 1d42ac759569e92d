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

  // The phase functions are compiled into the library (models/src/lif_curr.cpp), so that they run
  // as the library's build made them whatever the flags of the program using them.
  static Constants derive(const Parameters& p, double dt);
  static State initial_state(const Parameters& p, std::size_t n);
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes);
  static void reset(State& s, const Constants& c, const StepContext& ctx, std::span<const Index> spiked);

  static float* port(State& s, std::size_t) { return s.i_syn.data(); }
  static double read(const State& s, std::size_t variable, Index i) { return variable == 0 ? s.v[i] : s.i_syn[i]; }
};

static_assert(NeuronModel<LifCurr>);

}  // namespace neuroshard::models
