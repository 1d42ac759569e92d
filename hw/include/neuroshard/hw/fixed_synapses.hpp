#pragma once
// Integer synapses: connectivity descriptions for Partition::connect whose projections add
// integer weights straight into a FixedCompartment's dendritic accumulator, as Lava's
// bit-accurate Dense does: a synapse group (one projection) shares one weight exponent; the
// mantissas of the spikes that reach a target in one step are summed, and the sum is shifted by
// the exponent and by 6 into u units (fixed::synaptic_input). Mantissas must be what a synapse
// memory of `weight_bits` bits stores (stored_weights); the build refuses any other value. Delays
// are in steps on top of the one-step delivery of every spike.
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/core/projection.hpp"

namespace neuroshard::hw {

using IntMatrix = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic>;

// The sign mode of a weight group, from its signs: all >= 0 excitatory (an all-zero group too),
// all <= 0 inhibitory, else mixed. A mixed group spends one of the weight bits on the sign.
enum class WeightSign { Excitatory, Inhibitory, Mixed };
WeightSign weight_sign_of(const IntMatrix& weights);

// What a synapse memory of `weight_bits` (1 .. 8) bits stores for integer weights, as Lava's Dense
// (clip_weights, truncate_weights): clipped to 0 .. 255 (excitatory), -255 .. 0 (inhibitory) or
// -256 .. 255 (mixed), then the low 8 - weight_bits bits (one more when mixed) dropped, toward
// -infinity (of the magnitude, for inhibitory groups). So 8-bit mixed weights lose their lowest
// bit: 255 -> 254, 1 -> 0, -1 -> -2.
IntMatrix stored_weights(const IntMatrix& weights, int weight_bits = 8);

// Every source to every target; mantissas and delay_steps are (sources x targets). An empty
// delay_steps gives every synapse `uniform_delay_steps`.
struct FixedDense {
  IntMatrix mantissas;
  IntMatrix delay_steps{};
  int exponent = 0;
  std::int32_t uniform_delay_steps = 0;
  int weight_bits = 8;

  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

// Source i to target i, one weight for all.
struct FixedOneToOne {
  std::int32_t mantissa = 0;
  int exponent = 0;
  std::int32_t delay_steps = 0;

  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

// Source i to every target j != i, one weight for all.
struct FixedAllToAllButSelf {
  std::int32_t mantissa = 0;
  int exponent = 0;
  std::int32_t delay_steps = 0;

  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

}  // namespace neuroshard::hw
