#pragma once
// The bit-accurate integer compartment of a Loihi-style core (current-based LIF), a neuron model
// of the engine, with Lava's bit-accurate arithmetic. One step, exactly as in docs/hardware.md:
//   u = v = 0 first, at the steps of a periodic reset (reset_interval > 0)
//   a = dendritic sum of this step, wrapped to accumulator_bits
//   u = wrap24(decay_current(u, du) + a)                 keeps u (4096 - (du + 1)) / 4096
//   v = max(v_min, sat24(decay(v, dv) + u + bias))      unless refractory: v held (at 0)
//   spike if v > threshold (and, with a hold-off, more than holdoff_steps since the last spike)
//   on a spike: v = 0, held for refractory_steps steps
// decay() truncates toward zero. Integer synapses (fixed_synapses.hpp) add straight into the
// integer accumulator; the float port "a_in" accepts float projections too, truncated toward zero.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/hw/compartment_firing.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"

namespace neuroshard::hw {

struct FixedCompartment {
  static constexpr std::string_view name = "compartment_fixed";
  static constexpr std::array<std::string_view, 1> ports{"a_in"};
  static constexpr std::array<std::string_view, 5> variables{"u", "v", "threshold", "refractory", "active"};

  struct Parameters {
    std::int32_t du = 0, dv = 0;                    // 12-bit decay fields, 0 .. 4095 (u's is offset by one)
    std::vector<std::int32_t> threshold_mantissas{0};  // one for all neurons, or one per neuron (17 bit)
    std::vector<std::int32_t> bias_mantissas{0};    // 13-bit signed; one for all neurons, or one per neuron
    std::vector<int> bias_exponents{0};             // 0 .. 7; one for all neurons, or one per neuron
    std::int32_t refractory_steps = 0;              // v held at 0 for this many steps after a spike
    std::int32_t holdoff_steps = 0;                 // > 0: a spike needs more steps than this since the last one
    std::int32_t v_min = -fixed::kStateMax;         // lower saturation of v
    std::int32_t u_init = 0, v_init = 0;
    int accumulator_bits = fixed::kStateBits;       // width of the per-step dendritic sum (with sign)
    // > 0: u and v are cleared at the start of every step t with t % reset_interval == reset_phase
    // (t counted from 0), as Lava's LIFReset does with time_step = t + 1.
    std::int32_t reset_interval = 0, reset_phase = 0;
  };

  struct Constants {
    std::int32_t du, dv, refractory_steps, holdoff_steps, v_min;
    int accumulator_bits;
    std::int32_t reset_interval, reset_phase;
  };

  struct State {
    AlignedVector<std::int32_t> u, v, threshold;  // threshold in v units (mantissa << 6)
    AlignedVector<std::int32_t> bias;             // v units (mantissa << exponent)
    AlignedVector<std::int32_t> refractory_left, since_spike;
    AlignedVector<std::int32_t> accumulator;      // integer synapses add here (u units)
    AlignedVector<float> float_input;             // float projections add here
    AlignedVector<std::uint8_t> active;           // 1 if the last update had any work to do
  };

  static Constants derive(const Parameters& p, double) {
    require_in_range("du", p.du, 0, fixed::kDecayUnity - 1);
    require_in_range("dv", p.dv, 0, fixed::kDecayUnity - 1);
    for (std::int32_t m : p.threshold_mantissas) require_in_range("threshold_mantissa", m, 0, fixed::kThresholdMantissaMax);
    if (p.threshold_mantissas.empty()) fail_parameter("threshold_mantissas must hold one value or one per neuron, got none");
    if (p.bias_mantissas.empty()) fail_parameter("bias_mantissas must hold one value or one per neuron, got none");
    if (p.bias_exponents.empty()) fail_parameter("bias_exponents must hold one value or one per neuron, got none");
    for (std::int32_t m : p.bias_mantissas) require_in_range("bias_mantissa", m, -fixed::kBiasMantissaMax - 1, fixed::kBiasMantissaMax);
    for (int e : p.bias_exponents) require_in_range("bias_exponent", e, 0, fixed::kBiasExponentMax);
    require_in_range("refractory_steps", p.refractory_steps, 0, 1 << 20);
    require_in_range("holdoff_steps", p.holdoff_steps, 0, 1 << 28);
    require_in_range("v_min", p.v_min, -fixed::kStateMax, 0);
    require_in_range("u_init", p.u_init, -fixed::kStateMax - 1, fixed::kStateMax);
    require_in_range("v_init", p.v_init, -fixed::kStateMax, fixed::kStateMax);
    require_in_range("accumulator_bits", p.accumulator_bits, 2, 32);
    require_in_range("reset_interval", p.reset_interval, 0, 1 << 30);
    require_in_range("reset_phase", p.reset_phase, 0, std::max(0, p.reset_interval - 1));
    return {p.du, p.dv, p.refractory_steps, p.holdoff_steps, p.v_min, p.accumulator_bits, p.reset_interval, p.reset_phase};
  }

  static State initial_state(const Parameters& p, std::size_t n) {
    const auto one_or_n = [n](std::string_view what, std::size_t size) {
      if (size != 1 && size != n) fail_parameter("{} has {} values, expected 1 or {} (one per neuron)", what, size, n);
    };
    one_or_n("threshold_mantissas", p.threshold_mantissas.size());
    one_or_n("bias_mantissas", p.bias_mantissas.size());
    one_or_n("bias_exponents", p.bias_exponents.size());
    const auto at = [](const auto& values, std::size_t i) { return values[values.size() == 1 ? 0 : i]; };
    State s;
    s.u.assign(n, p.u_init);
    s.v.assign(n, std::max(p.v_init, p.v_min));
    s.threshold.resize(n);
    s.bias.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      s.threshold[i] = fixed::threshold_value(at(p.threshold_mantissas, i));
      s.bias[i] = fixed::bias_value(at(p.bias_mantissas, i), at(p.bias_exponents, i));
    }
    s.refractory_left.assign(n, 0);
    s.since_spike.assign(n, kLongAgo);
    s.accumulator.assign(n, 0);
    s.float_input.assign(n, 0.f);
    s.active.assign(n, 0);
    return s;
  }

  static void integrate(State& s, const Constants& c, const StepContext& ctx) {
    const std::size_t n = s.u.size();
    if (c.reset_interval > 0 && ctx.step % c.reset_interval == c.reset_phase) {
      std::fill(s.u.begin(), s.u.end(), 0);
      std::fill(s.v.begin(), s.v.end(), 0);
    }
    std::int32_t* __restrict u = s.u.data();
    std::int32_t* __restrict v = s.v.data();
    std::int32_t* __restrict left = s.refractory_left.data();
    std::int32_t* __restrict since = s.since_spike.data();
    std::int32_t* __restrict acc = s.accumulator.data();
    float* __restrict facc = s.float_input.data();
    std::uint8_t* __restrict active = s.active.data();
    const std::int32_t* __restrict bias = s.bias.data();
    // Two passes of few types each, constants as values, selects instead of std::min/max
    // references: both loops vectorise. The first gathers this step's input into acc.
    const std::int32_t du = c.du, dv = c.dv, v_min = c.v_min;
    const int unused_bits = 32 - c.accumulator_bits;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t a = fixed::dendritic_sum(acc[i], facc[i], unused_bits);
      acc[i] = a;
      facc[i] = 0.f;
      active[i] = static_cast<std::uint8_t>((a | u[i] | v[i] | bias[i]) != 0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t usum = static_cast<std::uint32_t>(fixed::decay_current(u[i], du)) + static_cast<std::uint32_t>(acc[i]);
      const std::int32_t ui = static_cast<std::int32_t>(usum << 8) >> 8;  // wrap to 24 bits
      acc[i] = 0;
      u[i] = ui;
      const std::int32_t vn = fixed::decay(v[i], dv) + ui + bias[i];  // |vn| < 2^25: no overflow
      const std::int32_t vs = vn > fixed::kStateMax ? fixed::kStateMax : vn < -fixed::kStateMax ? -fixed::kStateMax : vn;
      const std::int32_t vi = vs > v_min ? vs : v_min;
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
    reset_compartments(s, std::int32_t{0}, c.refractory_steps, spiked);
  }

  static float* port(State& s, std::size_t) { return s.float_input.data(); }
  // The integer dendritic accumulator, for integer synapses.
  static std::int32_t* integer_port(State& s) { return s.accumulator.data(); }

  static double read(const State& s, std::size_t variable, Index i) {
    switch (variable) {
      case 0: return s.u[i];
      case 1: return s.v[i];
      case 2: return s.threshold[i];
      case 3: return s.refractory_left[i];
      default: return s.active[i];
    }
  }

 private:
  static constexpr std::int32_t kLongAgo = std::int32_t{1} << 30;
};

static_assert(NeuronModel<FixedCompartment>);

}  // namespace neuroshard::hw
