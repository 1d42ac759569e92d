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
  static constexpr std::array<std::string_view, 1> learned{"theta"};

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

  // The phase functions are compiled into the library (models/src/lif_cond_adaptive.cpp), so that
  // they run as the library's build made them whatever the flags of the program using them.
  static Constants derive(const Parameters& p, double dt);
  static State initial_state(const Parameters& p, std::size_t n);
  // Integrates and tests the thresholds in one pass (with theta's gain of this step); threshold()
  // lists what the test found.
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes);
  static void reset(State& s, const Constants& c, const StepContext& ctx, std::span<const Index> spiked);
  // Quiet when no neuron can reach its threshold as it relaxes, whatever its timer: theta only
  // decays towards zero while relaxing, so its lowest value over the stretch is at one end.
  static bool quiet(const State& s, const Constants& c, const StepContext& ctx, Step steps);
  static void relax(State& s, const Constants& c, const StepContext& ctx, Step steps);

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
  static bool write(State& s, std::size_t variable, Index i, double value) {
    if (variable != 3) return false;
    s.set_theta(i, value);
    return true;
  }

 private:
  static constexpr std::int32_t kSinceCap = 1 << 30;  // steps since the last spike stop counting here

  static bool integrate_and_test(const Constants& c, std::size_t n, float theta_gain, const float* __restrict theta,
                                 float* __restrict v, float* __restrict ge, float* __restrict gi,
                                 std::int32_t* __restrict refractory_left, std::int32_t* __restrict since,
                                 std::int32_t* __restrict fired);
  static void fold_theta_gain(State& s);
};

static_assert(RelaxableModel<LifCondAdaptive>);

}  // namespace neuroshard::models
