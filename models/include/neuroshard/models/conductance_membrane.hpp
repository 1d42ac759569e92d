#pragma once
// The membrane shared by the conductance-based LIF models:
//   tau_m dv/dt = (E_rest - v) + g_e (E_exc - v) + g_i (E_inh - v),  dg/dt = -g / tau_g,
// v frozen while refractory. One neuron's step is a plain function of its values, which the models
// call from their flat loops over structure-of-arrays so that those auto-vectorise.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "neuroshard/core/time.hpp"

namespace neuroshard::models {

// `keep ? kept : other`, written as a blend of bit patterns. Under the default -ftrapping-math
// the vectoriser refuses to compute a floating-point value that a plain ?: would discard in some
// lanes, and leaves the whole loop scalar; the blend gives the same bits and vectorises.
inline float blend(bool keep, float kept, float other) {
  const std::uint32_t mask = keep ? ~std::uint32_t{0} : std::uint32_t{0};
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(kept) & mask) | (std::bit_cast<std::uint32_t>(other) & ~mask));
}

struct ConductanceMembraneConstants {
  float dt_over_tau_m, e_rest, e_exc, e_inh, ge_decay, gi_decay;
};

// One forward-Euler step of one neuron's membrane (frozen while `refractory_left` > 0, counted
// after this step's decrement), shared by the models' integration passes.
inline float membrane_step(const ConductanceMembraneConstants& c, float v, float ge, float gi,
                           std::int32_t refractory_left) {
  const float dv = ((c.e_rest - v) + ge * (c.e_exc - v) + gi * (c.e_inh - v)) * c.dt_over_tau_m;
  return blend(refractory_left > 0, v, v + dv);
}

inline std::int32_t count_down(std::int32_t refractory_left) { return refractory_left > 0 ? refractory_left - 1 : 0; }

// Closed-form relaxation over a quiet stretch (no input; for Partition::run_relaxed). A conductance
// is negligible below kQuietConductance: what one of that size still adds to v before it has
// decayed, g x tau_g / tau_m x |E - v|, is under a fifth of a float's resolution of a membrane
// potential of tens of millivolts for the reference's time constants.
inline constexpr float kQuietConductance = 1e-7f;

inline bool conductances_quiet(std::size_t n, const float* __restrict ge, const float* __restrict gi) {
  int quiet = 1;  // int, not bool: `&` keeps the loop branch-free and vectorised
  for (std::size_t i = 0; i < n; ++i)
    quiet &= static_cast<int>(std::fabs(ge[i]) <= kQuietConductance) & static_cast<int>(std::fabs(gi[i]) <= kQuietConductance);
  return quiet != 0;
}

// `steps` steps of membrane_step with the conductances taken as zero: the forward
// Euler recurrence v <- v + (E_rest - v) dt / tau_m solved in closed form, v = E_rest + (v -
// E_rest)(1 - dt / tau_m)^m, m counting the steps after the refractory freeze; the refractory
// counters and the conductances advance as stepping would advance them.
inline void relax_conductance_membrane(const ConductanceMembraneConstants& c, std::size_t n, float* __restrict v,
                                       float* __restrict ge, float* __restrict gi,
                                       std::int32_t* __restrict refractory_left, Step steps) {
  const double keep = 1.0 - static_cast<double>(c.dt_over_tau_m);
  const double keep_all = std::pow(keep, static_cast<double>(steps));
  const auto ge_factor = static_cast<float>(std::pow(static_cast<double>(c.ge_decay), static_cast<double>(steps)));
  const auto gi_factor = static_cast<float>(std::pow(static_cast<double>(c.gi_decay), static_cast<double>(steps)));
  for (std::size_t i = 0; i < n; ++i) {
    // A neuron with `left` refractory steps stays frozen for the first left - 1 of them.
    const Step left = refractory_left[i];
    const Step frozen = std::min(std::max<Step>(left - 1, 0), steps);
    const double factor = frozen == 0 ? keep_all : std::pow(keep, static_cast<double>(steps - frozen));
    v[i] = static_cast<float>(c.e_rest + (static_cast<double>(v[i]) - c.e_rest) * factor);
    refractory_left[i] = static_cast<std::int32_t>(std::max<Step>(left - steps, 0));
    ge[i] *= ge_factor;
    gi[i] *= gi_factor;
  }
}

// Whether a neuron relaxing towards E_rest stays below `threshold` (v moves monotonically from
// where it is to E_rest, so its highest value is the larger of the two), with a margin for the
// closed form's rounding.
inline bool stays_below(float v, float e_rest, float threshold) {
  constexpr float kMarginMv = 1e-3f;
  return std::max(v, e_rest) + kMarginMv < threshold;
}

}  // namespace neuroshard::models
