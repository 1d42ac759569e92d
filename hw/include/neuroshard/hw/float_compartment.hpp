#pragma once
// The float twin of FixedCompartment: the same current-based compartment, the same order of
// operations, in real numbers (no truncation, wrap or saturation). It is the model the
// conductance-based expert is mapped onto, and the model the quantiser turns into integers:
//   u = u (1 - du) + a
//   v = max(v_min, v (1 - dv) + u + bias)              unless refractory: v held (at 0)
//   spike if v > threshold (and more than holdoff_steps since the last spike, when > 0)
//   on a spike: v = 0, held for refractory_steps steps
// Units are the mapping's: v in mV relative to the reset potential, u and a in mV per step.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/hw/compartment_firing.hpp"

namespace neuroshard::hw {

struct FloatCompartment {
  static constexpr std::string_view name = "compartment_float";
  static constexpr std::array<std::string_view, 1> ports{"a_in"};
  static constexpr std::array<std::string_view, 4> variables{"u", "v", "threshold", "refractory"};

  struct Parameters {
    double du = 0, dv = 0;                  // fraction of u / v lost per step, 0 .. 1
    std::vector<double> thresholds{0.0};    // one for all neurons, or one per neuron
    double bias = 0;                        // added to v every (non-refractory) step
    std::int32_t refractory_steps = 0;      // v held at 0 for this many steps after a spike
    std::int32_t holdoff_steps = 0;         // > 0: a spike needs more steps than this since the last one
    double v_min = -std::numeric_limits<double>::infinity();
    double u_init = 0, v_init = 0;
  };

  struct Constants {
    float u_keep, v_keep, bias, v_min;
    std::int32_t refractory_steps, holdoff_steps;
  };

  struct State {
    AlignedVector<float> u, v, threshold, input;
    AlignedVector<std::int32_t> refractory_left, since_spike;
  };

  static Constants derive(const Parameters& p, double) {
    if (!(p.du >= 0 && p.du <= 1)) fail_parameter("du must be in [0, 1], got {}", p.du);
    if (!(p.dv >= 0 && p.dv <= 1)) fail_parameter("dv must be in [0, 1], got {}", p.dv);
    if (p.thresholds.empty()) fail_parameter("thresholds must hold one value or one per neuron, got none");
    require_non_negative("refractory_steps", p.refractory_steps);
    require_non_negative("holdoff_steps", p.holdoff_steps);
    if (!(p.v_min <= 0)) fail_parameter("v_min must be <= 0 (the reset potential), got {}", p.v_min);
    return {float(1.0 - p.du), float(1.0 - p.dv), float(p.bias),
            p.v_min < -1e30 ? -std::numeric_limits<float>::infinity() : float(p.v_min), p.refractory_steps,
            p.holdoff_steps};
  }

  static State initial_state(const Parameters& p, std::size_t n) {
    if (p.thresholds.size() != 1 && p.thresholds.size() != n)
      fail_parameter("thresholds has {} values, expected 1 or {} (one per neuron)", p.thresholds.size(), n);
    State s;
    s.u.assign(n, float(p.u_init));
    s.v.assign(n, float(std::max(p.v_init, p.v_min)));
    s.threshold.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.threshold[i] = float(p.thresholds[p.thresholds.size() == 1 ? 0 : i]);
    s.input.assign(n, 0.f);
    s.refractory_left.assign(n, 0);
    s.since_spike.assign(n, kLongAgo);
    return s;
  }

  static void integrate(State& s, const Constants& c, const StepContext&) {
    const std::size_t n = s.u.size();
    float* __restrict u = s.u.data();
    float* __restrict v = s.v.data();
    float* __restrict in = s.input.data();
    std::int32_t* __restrict left = s.refractory_left.data();
    std::int32_t* __restrict since = s.since_spike.data();
    // Constants as values and a select instead of std::max's reference: the loop vectorises.
    const float u_keep = c.u_keep, v_keep = c.v_keep, bias = c.bias, v_min = c.v_min;
    for (std::size_t i = 0; i < n; ++i) {
      const float ui = u[i] * u_keep + in[i];
      in[i] = 0.f;
      u[i] = ui;
      const float vn = v[i] * v_keep + ui + bias;
      const float vi = vn > v_min ? vn : v_min;
      const bool held = left[i] > 0;
      v[i] = held ? v[i] : vi;
      left[i] = held ? left[i] - 1 : 0;
      since[i] += since[i] < kLongAgo ? 1 : 0;
    }
  }

  static void threshold(State& s, const Constants& c, const StepContext&, std::vector<Index>& spikes) {
    collect_compartment_spikes(s, c.holdoff_steps, spikes);
  }

  static void reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
    reset_compartments(s, 0.f, c.refractory_steps, spiked);
  }

  static float* port(State& s, std::size_t) { return s.input.data(); }
  static double read(const State& s, std::size_t variable, Index i) {
    switch (variable) {
      case 0: return s.u[i];
      case 1: return s.v[i];
      case 2: return s.threshold[i];
      default: return s.refractory_left[i];
    }
  }

 private:
  static constexpr std::int32_t kLongAgo = std::int32_t{1} << 30;
};

static_assert(NeuronModel<FloatCompartment>);

}  // namespace neuroshard::hw
