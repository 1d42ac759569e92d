#pragma once
// Plain conductance-based LIF (the reference's inhibitory population): fixed threshold,
// reset, refractory period that freezes v.
#include <algorithm>
#include <array>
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

struct LifCond {
  static constexpr std::string_view name = "lif_cond";
  static constexpr std::array<std::string_view, 2> ports{"ge", "gi"};
  static constexpr std::array<std::string_view, 3> variables{"v", "ge", "gi"};

  struct Parameters {
    double e_rest_mv = -60, v_reset_mv = -45, v_thresh_mv = -40;
    double e_exc_mv = 0, e_inh_mv = -85;
    double tau_m_ms = 10, tau_ge_ms = 1.0, tau_gi_ms = 0.5;
    double refractory_ms = 2, v_init_mv = -100;
    Integration conductances = Integration::Euler;
  };

  struct Constants {
    ConductanceMembraneConstants membrane;
    float v_reset, v_thresh;
    std::int32_t refractory_steps;
  };

  struct State {
    AlignedVector<float> v, ge, gi;
    AlignedVector<std::int32_t> refractory_left;
    AlignedVector<std::int32_t> fired;  // the threshold tests of the last integrate (0 or 1) ...
    bool any_fired = false;             // ... and whether any of them passed
  };

  // The phase functions are compiled into the library (models/src/lif_cond.cpp), so that they run
  // as the library's build made them whatever the flags of the program using them.
  static Constants derive(const Parameters& p, double dt);
  static State initial_state(const Parameters& p, std::size_t n);
  // Integrates and tests the thresholds in one pass; threshold() lists what the test found.
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes);
  static void reset(State& s, const Constants& c, const StepContext& ctx, std::span<const Index> spiked);
  static bool quiet(const State& s, const Constants& c, const StepContext& ctx, Step steps);
  static void relax(State& s, const Constants& c, const StepContext& ctx, Step steps);

  static float* port(State& s, std::size_t port) { return port == 0 ? s.ge.data() : s.gi.data(); }
  static double read(const State& s, std::size_t variable, Index i) {
    return variable == 0 ? s.v[i] : variable == 1 ? s.ge[i] : s.gi[i];
  }

 private:
  static bool integrate_and_test(const Constants& c, std::size_t n, float* __restrict v, float* __restrict ge,
                                 float* __restrict gi, std::int32_t* __restrict refractory_left,
                                 std::int32_t* __restrict fired);
};

static_assert(RelaxableModel<LifCond>);

}  // namespace neuroshard::models
