#pragma once
// The reference's conductance-based LIF in integer arithmetic, as a neuron program of a core with
// programmable neurons (Loihi 2 style). Not a fixed-function compartment: the driving forces
// (E - v) are computed every step, so nothing is frozen or folded into the leak as the
// current-based mapping must. One hardware step, exactly as in docs/hardware.md section 1b:
//   g_e = sat24(g_e + a_e),  g_i = sat24(g_i + a_i)          a: this step's wrapped dendritic sums
//   refractory = max(refractory - 1, 0); held = refractory > 0
//   repeat `substeps` times (the reference's Euler step inside a longer hardware step):
//     J  = (E_rest - v) + tz((g_e (E_exc - v) + g_i (E_inh - v)), conductance_shift)
//     v  = held ? v : sat24(v + tz(J * membrane_multiplier, membrane_shift))
//     g_e = decay(g_e, dge), g_i = decay(g_i, dgi)
//   spike if v > threshold, not held, and more than holdoff_steps since the last spike
//   on a spike: v = v_reset, refractory = refractory_steps, steps since spike = 0
// tz(x, s) is x / 2^s truncated toward zero, decay() the 12-bit decay of fixed_arithmetic.hpp.
// Voltages are in v units (an integer per mV chosen by the quantiser), conductances in units of
// 2^-conductance_shift of the leak conductance. Products are formed in 64 bits (the program's
// wide multiply); every stored value is a 24-bit register.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/hw/compartment_firing.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"

namespace neuroshard::hw {

namespace fixed {

// x / 2^shift, truncated toward zero (an arithmetic shift alone would floor negative values).
inline constexpr std::int64_t shift_toward_zero(std::int64_t x, int shift) {
  return (x + ((x >> 63) & ((std::int64_t{1} << shift) - 1))) >> shift;
}

}  // namespace fixed

struct FixedConductanceCompartment {
  static constexpr std::string_view name = "conductance_fixed";
  static constexpr std::array<std::string_view, 2> ports{"ge", "gi"};
  static constexpr std::array<std::string_view, 6> variables{"v", "ge", "gi", "threshold", "refractory", "active"};

  struct Parameters {
    std::int32_t e_rest = 0, e_exc = 0, e_inh = 0;  // reversal potentials, v units
    std::int32_t v_reset = 0, v_init = 0;
    std::vector<std::int32_t> thresholds{fixed::kStateMax};  // v units: one for all, or one per neuron
    std::int32_t dge = 0, dgi = 0;                  // 12-bit conductance decays per substep
    int conductance_shift = 13;                     // g units per leak conductance: 2^shift
    std::int32_t membrane_multiplier = 0;           // dt / tau_m = multiplier / 2^membrane_shift (16 bits)
    int membrane_shift = 0;
    std::int32_t substeps = 1;                      // Euler steps per hardware step
    std::int32_t refractory_steps = 0;              // hardware steps; v is held while the count is > 0
    std::int32_t holdoff_steps = 0;                 // a spike needs more hardware steps than this since the last
    int accumulator_bits = fixed::kStateBits;       // width of each per-step dendritic sum (with sign)
  };

  struct Constants {
    std::int32_t e_rest, e_exc, e_inh, v_reset, dge, dgi, multiplier, substeps, refractory_steps, holdoff_steps;
    int conductance_shift, membrane_shift, accumulator_bits;
  };

  struct State {
    AlignedVector<std::int32_t> v, ge, gi, threshold;
    AlignedVector<std::int32_t> refractory_left, since_spike;
    AlignedVector<std::int32_t> accumulator_e, accumulator_i;  // integer synapses add here (g units)
    AlignedVector<float> float_e, float_i;                    // float projections add here
    AlignedVector<std::uint8_t> active;                       // 1 if the last update had any work to do
  };

  static Constants derive(const Parameters& p, double) {
    using Field = std::pair<std::string_view, std::int32_t>;
    for (const auto& [field, value] : std::initializer_list<Field>{
             {"e_rest", p.e_rest}, {"e_exc", p.e_exc}, {"e_inh", p.e_inh}, {"v_reset", p.v_reset}, {"v_init", p.v_init}})
      require_in_range(field, value, -fixed::kStateMax, fixed::kStateMax);
    if (p.thresholds.empty()) fail_parameter("thresholds must hold one value or one per neuron, got none");
    for (std::int32_t t : p.thresholds) require_in_range("threshold", t, -fixed::kStateMax, fixed::kStateMax);
    require_in_range("dge", p.dge, 0, fixed::kDecayUnity - 1);
    require_in_range("dgi", p.dgi, 0, fixed::kDecayUnity - 1);
    // >= 12 bounds |J| by 2^37, so that J * multiplier fits 64 bits with room to spare.
    require_in_range("conductance_shift", p.conductance_shift, 12, 20);
    require_in_range("membrane_multiplier", p.membrane_multiplier, 0, 0xFFFF);
    require_in_range("membrane_shift", p.membrane_shift, 0, 40);
    require_in_range("substeps", p.substeps, 1, 64);
    require_in_range("refractory_steps", p.refractory_steps, 0, 1 << 20);
    require_in_range("holdoff_steps", p.holdoff_steps, 0, 1 << 28);
    require_in_range("accumulator_bits", p.accumulator_bits, 2, 32);
    return {p.e_rest,           p.e_exc,           p.e_inh,          p.v_reset,           p.dge,
            p.dgi,              p.membrane_multiplier, p.substeps,   p.refractory_steps,  p.holdoff_steps,
            p.conductance_shift, p.membrane_shift, p.accumulator_bits};
  }

  static State initial_state(const Parameters& p, std::size_t n) {
    if (p.thresholds.size() != 1 && p.thresholds.size() != n)
      fail_parameter("thresholds has {} values, expected 1 or {} (one per neuron)", p.thresholds.size(), n);
    State s;
    s.v.assign(n, p.v_init);
    s.ge.assign(n, 0);
    s.gi.assign(n, 0);
    s.threshold.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.threshold[i] = p.thresholds[p.thresholds.size() == 1 ? 0 : i];
    s.refractory_left.assign(n, 0);
    s.since_spike.assign(n, 0);  // as the reference's timer: the hold-off applies from the start too
    s.accumulator_e.assign(n, 0);
    s.accumulator_i.assign(n, 0);
    s.float_e.assign(n, 0.f);
    s.float_i.assign(n, 0.f);
    s.active.assign(n, 0);
    return s;
  }

  static void integrate(State& s, const Constants& c, const StepContext&) {
    const std::size_t n = s.v.size();
    std::int32_t* __restrict v = s.v.data();
    std::int32_t* __restrict ge = s.ge.data();
    std::int32_t* __restrict gi = s.gi.data();
    std::int32_t* __restrict left = s.refractory_left.data();
    std::int32_t* __restrict since = s.since_spike.data();
    std::uint8_t* __restrict active = s.active.data();
    gather_input(n, c.accumulator_bits, s.accumulator_e.data(), s.float_e.data(), ge);
    gather_input(n, c.accumulator_bits, s.accumulator_i.data(), s.float_i.data(), gi);
    const std::int32_t e_rest32 = c.e_rest, substeps = c.substeps;
    for (std::size_t i = 0; i < n; ++i) active[i] = static_cast<std::uint8_t>((ge[i] | gi[i] | (v[i] ^ e_rest32)) != 0);
    for (std::size_t i = 0; i < n; ++i) {
      left[i] = left[i] > 0 ? left[i] - 1 : 0;  // v is held this step while the count is still > 0
      since[i] += since[i] < kLongAgo ? 1 : 0;
    }
    // The usual substep counts have their own loops, unrolled at compile time (state stays in
    // registers across substeps); any other count runs one substep per pass. Both vectorise.
    if (substeps == 1) return euler_substeps<1>(c, n, v, ge, gi, left);
    if (substeps == 2) return euler_substeps<2>(c, n, v, ge, gi, left);
    for (std::int32_t k = 0; k < substeps; ++k) euler_substeps<1>(c, n, v, ge, gi, left);
  }

  static void threshold(State& s, const Constants& c, const StepContext&, std::vector<Index>& spikes) {
    collect_compartment_spikes(s, c.holdoff_steps, spikes);
  }

  static void reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
    reset_compartments(s, c.v_reset, c.refractory_steps, spiked);
  }

  static float* port(State& s, std::size_t port) { return port == 0 ? s.float_e.data() : s.float_i.data(); }
  // The integer dendritic accumulators, for integer synapses: 0 feeds g_e, 1 feeds g_i.
  static std::int32_t* integer_port(State& s, std::size_t port) {
    return port == 0 ? s.accumulator_e.data() : s.accumulator_i.data();
  }

  static double read(const State& s, std::size_t variable, Index i) {
    switch (variable) {
      case 0: return s.v[i];
      case 1: return s.ge[i];
      case 2: return s.gi[i];
      case 3: return s.threshold[i];
      case 4: return s.refractory_left[i];
      default: return s.active[i];
    }
  }

 private:
  static constexpr std::int32_t kLongAgo = std::int32_t{1} << 30;

  // S Euler steps of every neuron; v is kept where the refractory count is > 0. The constants
  // come by value, so that stores to the state cannot alias them and they stay in registers.
  template <int S>
  static void euler_substeps(const Constants c, std::size_t n, std::int32_t* __restrict v, std::int32_t* __restrict ge,
                             std::int32_t* __restrict gi, const std::int32_t* __restrict left) {
    const std::int64_t e_rest = c.e_rest, e_exc = c.e_exc, e_inh = c.e_inh, multiplier = c.multiplier;
    for (std::size_t i = 0; i < n; ++i) {
      std::int64_t vi = v[i];
      std::int32_t gei = ge[i], gii = gi[i];
      const std::int64_t keep = left[i] > 0 ? -1 : 0;  // all bits while held
      for (int k = 0; k < S; ++k) {
        const std::int64_t drive = std::int64_t{gei} * (e_exc - vi) + std::int64_t{gii} * (e_inh - vi);
        const std::int64_t j = (e_rest - vi) + fixed::shift_toward_zero(drive, c.conductance_shift);
        const std::int64_t next =
            fixed::saturate(vi + fixed::shift_toward_zero(j * multiplier, c.membrane_shift), fixed::kStateBits);
        vi = (vi & keep) | (next & ~keep);
        gei = fixed::decay(gei, c.dge);
        gii = fixed::decay(gii, c.dgi);
      }
      v[i] = static_cast<std::int32_t>(vi);
      ge[i] = gei;
      gi[i] = gii;
    }
  }

  // g += this step's input: the integer sum wrapped to the accumulator width, float input
  // truncated toward zero into it; g saturates at 24 bits. Clears both accumulators.
  static void gather_input(std::size_t n, int accumulator_bits, std::int32_t* __restrict acc, float* __restrict facc,
                           std::int32_t* __restrict g) {
    const int unused_bits = 32 - accumulator_bits;
    for (std::size_t i = 0; i < n; ++i) {
      g[i] = fixed::saturate(std::int64_t{g[i]} + fixed::dendritic_sum(acc[i], facc[i], unused_bits), fixed::kStateBits);
      acc[i] = 0;
      facc[i] = 0.f;
    }
  }
};

static_assert(NeuronModel<FixedConductanceCompartment>);

}  // namespace neuroshard::hw
