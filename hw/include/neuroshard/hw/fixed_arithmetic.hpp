#pragma once
// The integer arithmetic of a Loihi-style compartment and synapse, as documented in
// docs/hardware.md. It is the arithmetic of Lava's bit-accurate Loihi model (PyLifModelBitAcc,
// PyDenseModelBitAcc), checked step by step against vectors Lava computed
// (test/hw/test_lava_bit_accuracy.cpp); both chip profiles use it. Every function is exact
// two's-complement integer work: no floating point, no undefined behaviour on overflow (wrapping
// goes through unsigned arithmetic).
#include <cstdint>

namespace neuroshard::hw::fixed {

inline constexpr int kStateBits = 24;                                 // u and v
inline constexpr std::int32_t kStateMax = (std::int32_t{1} << (kStateBits - 1)) - 1;
inline constexpr int kDecayBits = 12;                                 // du, dv in 0 .. 4095
inline constexpr std::int32_t kDecayUnity = std::int32_t{1} << kDecayBits;
inline constexpr int kThresholdShift = 6;                             // threshold = mantissa << 6
inline constexpr int kThresholdMantissaBits = 17;                     // unsigned
inline constexpr std::int32_t kThresholdMantissaMax = (std::int32_t{1} << kThresholdMantissaBits) - 1;
inline constexpr int kActivationShift = 6;                            // weight units -> u units
inline constexpr int kBiasMantissaBits = 13;                          // signed
inline constexpr std::int32_t kBiasMantissaMax = (std::int32_t{1} << (kBiasMantissaBits - 1)) - 1;
inline constexpr int kBiasExponentMax = 7;
inline constexpr int kWeightExponentMin = -7, kWeightExponentMax = 7;
inline constexpr int kWeightMantissaBits = 8;                         // magnitude; fewer bits drop low ones

// x * factor / 4096, truncated toward zero: sign(p) * (|p| >> 12). A negative value decays
// toward zero exactly like a positive one (arithmetic >> alone would floor it away from zero).
inline constexpr std::int32_t scale_toward_zero(std::int32_t x, std::int32_t factor) {
  const std::int64_t p = static_cast<std::int64_t>(x) * factor;
  const std::int64_t toward_zero = p + ((p >> 63) & (kDecayUnity - 1));
  return static_cast<std::int32_t>(toward_zero >> kDecayBits);
}

// A 12-bit decay field d keeps x * (4096 - d) / 4096: dv = 0 is no leak, 4095 keeps 1/4096.
inline constexpr std::int32_t decay(std::int32_t x, std::int32_t d) { return scale_toward_zero(x, kDecayUnity - d); }

// The synaptic current's field is offset by one: u keeps u * (4096 - (du + 1)) / 4096, so du = 0
// still loses 1/4096 a step and du = 4095 clears u (Lava's ds_offset = 1; nengo-loihi's emulator
// stores the same offset). The loss a field du stands for is (du + 1) / 4096.
inline constexpr std::int32_t kCurrentDecayOffset = 1;
inline constexpr std::int32_t decay_current(std::int32_t u, std::int32_t du) {
  return scale_toward_zero(u, kDecayUnity - (du + kCurrentDecayOffset));
}

// Keeps the low `bits` bits of x as a two's-complement number (what a `bits`-wide register holds).
inline constexpr std::int32_t wrap(std::int64_t x, int bits) {
  const int unused = 64 - bits;
  return static_cast<std::int32_t>(static_cast<std::int64_t>(static_cast<std::uint64_t>(x) << unused) >> unused);
}

// One step's dendritic sum: the integer synapses' sum plus float input truncated toward zero
// (clamped to +-1e9 first, so that the conversion is defined), wrapped to the accumulator's width
// (`unused_bits` = 32 - width). Branch-free, so that the loops calling it vectorise.
inline std::int32_t dendritic_sum(std::int32_t integer_sum, float float_sum, int unused_bits) {
  const float f = float_sum > 1.0e9f ? 1.0e9f : float_sum < -1.0e9f ? -1.0e9f : float_sum;
  const std::uint32_t sum = static_cast<std::uint32_t>(integer_sum) + static_cast<std::uint32_t>(static_cast<std::int32_t>(f));
  return static_cast<std::int32_t>(sum << unused_bits) >> unused_bits;
}

// Clamps x to the symmetric range +-(2^(bits-1) - 1).
inline constexpr std::int32_t saturate(std::int64_t x, int bits) {
  const std::int64_t max = (std::int64_t{1} << (bits - 1)) - 1;
  return static_cast<std::int32_t>(x > max ? max : x < -max ? -max : x);
}

// The dendritic input, in u units, of one synapse group's weight mantissas summed over the
// spikes that reach one target in one step: the sum is shifted by the group's exponent (-7 .. 7;
// a negative exponent floors the sum, not each weight), then by 6 into u units. So with e < 0 a
// lone synapse of mantissa 1 adds nothing while 2^-e of them add 64. Wraps like the register it
// feeds (the compartment wraps u at 24 bits).
inline constexpr std::int32_t synaptic_input(std::int32_t mantissa_sum, int exponent) {
  const std::int32_t activation = exponent >= 0 ? static_cast<std::int32_t>(static_cast<std::uint32_t>(mantissa_sum) << exponent)
                                                : mantissa_sum >> -exponent;
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(activation) << kActivationShift);
}

// What one mantissa is worth inside a sum, in u units: mantissa * 2^(6 + exponent), exact (a
// fraction for exponents below -6). The quantiser's error reports use it.
inline constexpr double weight_value(std::int32_t mantissa, int exponent) {
  const int shift = kActivationShift + exponent;
  return shift >= 0 ? static_cast<double>(mantissa) * static_cast<double>(std::int64_t{1} << shift)
                    : static_cast<double>(mantissa) / static_cast<double>(std::int64_t{1} << -shift);
}

// A bias of mantissa << exponent (exponent 0 .. 7), in u/v units.
inline constexpr std::int32_t bias_value(std::int32_t mantissa, int exponent) { return mantissa * (1 << exponent); }

// Threshold in v units from its 17-bit mantissa.
inline constexpr std::int32_t threshold_value(std::int32_t mantissa) { return mantissa << kThresholdShift; }

}  // namespace neuroshard::hw::fixed
