#pragma once
// Integer synapses: connectivity descriptions for Partition::connect whose projections add
// integer weights straight into a FixedCompartment's dendritic accumulator. A synapse group
// shares one weight exponent; each synapse contributes mantissa * 2^(6 + exponent) u units
// (fixed::scaled_weight). Delays are in steps on top of the one-step delivery of every spike.
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/core/projection.hpp"

namespace neuroshard::hw {

using IntMatrix = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic>;

// Every source to every target; mantissas and delay_steps are (sources x targets). An empty
// delay_steps gives every synapse `uniform_delay_steps`.
struct FixedDense {
  IntMatrix mantissas;
  IntMatrix delay_steps{};
  int exponent = 0;
  std::int32_t uniform_delay_steps = 0;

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
