#pragma once
// The Izhikevich (2003) neuron, written as a plug-in model: this file is all it takes to run a
// new neuron type in a partition. Nothing in core/ names it.
//   dv/dt = 0.04 v^2 + 5 v + 140 - u + I        (v in mV, t in ms)
//   du/dt = a (b v - u)
//   v >= v_peak:  v <- c,  u <- u + d
// with I = i_offset + i_syn, and i_syn the "i_syn" input port: projections add jumps to it and it
// decays with tau_syn. Forward Euler with the partition's dt; v and u are updated from the same
// old values.
#include <array>
#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/core/neuron_model.hpp"

namespace neuroshard::test_models {

struct Izhikevich {
  static constexpr std::string_view name = "izhikevich";
  static constexpr std::array<std::string_view, 1> ports{"i_syn"};
  static constexpr std::array<std::string_view, 3> variables{"v", "u", "i_syn"};

  // Defaults: regular spiking (a, b, c, d) = (0.02, 0.2, -65, 8).
  struct Parameters {
    double a = 0.02, b = 0.2, c_mv = -65, d = 8;
    double v_peak_mv = 30, i_offset = 0, tau_syn_ms = 5;
    double v_init_mv = -65;  // u starts at b * v_init
  };

  struct Constants {
    float dt, a, b, c, d, v_peak, i_offset, syn_decay;
  };

  struct State {
    AlignedVector<float> v, u, i_syn;
  };

  static Constants derive(const Parameters& p, double dt) {
    require_positive("a (recovery rate)", p.a);
    require_positive("tau_syn_ms", p.tau_syn_ms);
    if (!(p.c_mv < p.v_peak_mv))
      fail_parameter("c_mv (reset) = {} must be below v_peak_mv = {}, or the neuron would fire on every step",
                     p.c_mv, p.v_peak_mv);
    // Euler on the recovery variable is stable only while a dt < 1.
    if (!(p.a * dt < 1.0)) fail_parameter("a (recovery rate) = {} is too fast for dt = {} ms: a dt must be < 1", p.a, dt);
    return {float(dt),  float(p.a),       float(p.b),        float(p.c_mv),
            float(p.d), float(p.v_peak_mv), float(p.i_offset), float(std::exp(-dt / p.tau_syn_ms))};
  }

  static State initial_state(const Parameters& p, std::size_t n) {
    return {AlignedVector<float>(n, float(p.v_init_mv)), AlignedVector<float>(n, float(p.b * p.v_init_mv)),
            AlignedVector<float>(n, 0.f)};
  }

  static void integrate(State& s, const Constants& c, const StepContext&) {
    for (std::size_t i = 0; i < s.v.size(); ++i) {
      const float v = s.v[i], u = s.u[i];
      s.v[i] = v + c.dt * (0.04f * v * v + 5.f * v + 140.f - u + c.i_offset + s.i_syn[i]);
      s.u[i] = u + c.dt * c.a * (c.b * v - u);
      s.i_syn[i] *= c.syn_decay;
    }
  }

  static void threshold(State& s, const Constants& c, const StepContext&, std::vector<Index>& spikes) {
    for (std::size_t i = 0; i < s.v.size(); ++i)
      if (s.v[i] >= c.v_peak) spikes.push_back(static_cast<Index>(i));
  }

  static void reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
    for (Index i : spiked) {
      s.v[i] = c.c;
      s.u[i] += c.d;
    }
  }

  static float* port(State& s, std::size_t) { return s.i_syn.data(); }
  static double read(const State& s, std::size_t variable, Index i) {
    return variable == 0 ? s.v[i] : variable == 1 ? s.u[i] : s.i_syn[i];
  }
};

static_assert(NeuronModel<Izhikevich>);

}  // namespace neuroshard::test_models
