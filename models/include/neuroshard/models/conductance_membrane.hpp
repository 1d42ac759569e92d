#pragma once
// The membrane shared by the conductance-based LIF models:
//   tau_m dv/dt = (E_rest - v) + g_e (E_exc - v) + g_i (E_inh - v),  dg/dt = -g / tau_g,
// v frozen while refractory. Written as one flat loop over structure-of-arrays so that it
// auto-vectorises.
#include <bit>
#include <cstdint>
#include <vector>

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

inline void integrate_conductance_membrane(const ConductanceMembraneConstants& c, std::size_t n, float* __restrict v,
                                           float* __restrict ge, float* __restrict gi,
                                           std::int32_t* __restrict refractory_left) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t left = refractory_left[i] > 0 ? refractory_left[i] - 1 : 0;
    refractory_left[i] = left;
    const float vi = v[i];
    const float dv = ((c.e_rest - vi) + ge[i] * (c.e_exc - vi) + gi[i] * (c.e_inh - vi)) * c.dt_over_tau_m;
    v[i] = blend(left > 0, vi, vi + dv);
    ge[i] *= c.ge_decay;
    gi[i] *= c.gi_decay;
  }
}

}  // namespace neuroshard::models
