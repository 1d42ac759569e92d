#pragma once
// What the quantisers of both compartment kinds share: rounding, the 12-bit decays, and the
// weight groups (one group's weights, already in its target's integer units, become 8-bit or
// fewer mantissas sharing one exponent, with the report of what was lost).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

std::int32_t round_nearest(double x);

// The 12-bit decay field of a per-step loss d (1 - the per-step factor): round(4096 d) - offset,
// clipped to 0 .. 4095, where the field stands for a loss of (field + offset) / 4096 (offset 1 for
// the current u, fixed::kCurrentDecayOffset; 0 for v and conductances); `relative_error` is that
// of the stored loss against d.
std::int32_t quantise_decay(double d, double& relative_error, std::int32_t offset = 0);

inline constexpr std::int32_t kMantissaMagnitude = (std::int32_t{1} << fixed::kWeightMantissaBits) - 1;
// Below 0 the exponent floors each step's sum of mantissas by 2^-e. The quantiser starts at -6: with
// a mantissa step of 1 (8 bits, one sign) -6 holds every weight -7 can.
inline constexpr int kLowestUsefulExponent = -6;

struct QuantisedGroup {
  std::vector<std::int32_t> mantissas;
  int exponent = 0;
  GroupQuantisation report;
};

// `units` are the target's integer units per weight; `units_per_value` converts them back to the
// report's unit (v units per mV, or g units per leak conductance).
QuantisedGroup quantise_group(std::string name, std::span<const double> units, double units_per_value, int weight_bits,
                              WeightRounding rounding);

// The largest sum of |weight| into one target, in u units: every source of a (rows x cols,
// row-major) group firing in the same step.
std::int64_t column_worst_case(const std::vector<std::int32_t>& mantissas, int exponent, std::size_t rows, std::size_t cols);

// Throws ParameterError unless the options' weight bits are within the profile's.
void require_weight_bits(const ResourceProfile& profile, const QuantiserOptions& options);

// A dense group (sources x targets) of weights times `units_per_value`, quantised, with its
// delays (checked against the profile's axon delays) and the worst case of one step's input.
struct QuantisedDense {
  FixedDense synapses;
  QuantisedGroup group;
};
QuantisedDense quantise_dense(std::string name, const Eigen::MatrixXf& weights, double units_per_value,
                              const IntMatrix& delay_steps, const ResourceProfile& profile,
                              const QuantiserOptions& options);

}  // namespace neuroshard::hw
