#include "quantisation_common.hpp"

#include <algorithm>
#include <cmath>

#include "neuroshard/core/error.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"

namespace neuroshard::hw {

std::int32_t round_nearest(double x) { return static_cast<std::int32_t>(std::llround(x)); }

std::int32_t quantise_decay(double d, double& relative_error, std::int32_t offset) {
  const std::int32_t q = std::clamp(round_nearest(d * fixed::kDecayUnity) - offset, 0, fixed::kDecayUnity - 1);
  const double stored = (q + offset) / double(fixed::kDecayUnity);
  relative_error = d > 0 ? (stored - d) / d : 0.0;
  return q;
}

QuantisedGroup quantise_group(std::string name, std::span<const double> units, double units_per_value, int weight_bits,
                              WeightRounding rounding) {
  QuantisedGroup g;
  GroupQuantisation& r = g.report;
  r.name = std::move(name);
  r.weight_bits = weight_bits;
  double max_abs = 0;
  bool positive = false, negative = false;
  for (double x : units) {
    max_abs = std::max(max_abs, std::abs(x));
    positive |= x > 0;
    negative |= x < 0;
  }
  const bool mixed = positive && negative;
  r.sign_mode = mixed ? "mixed" : negative ? "inhibitory" : "excitatory";
  // The sign takes one of the bits: with one bit, no magnitude is left and every weight would be 0.
  if (mixed && weight_bits < 2)
    fail_parameter("weight group '{}' has weights of both signs and needs weight_bits >= 2 (one is the sign), got {}",
                   r.name, weight_bits);
  const int dropped = 8 - weight_bits + (mixed ? 1 : 0);
  const std::int32_t step = std::int32_t{1} << std::max(0, dropped);
  const std::int32_t max_mantissa = (kMantissaMagnitude / step) * step;

  int e = kLowestUsefulExponent;
  const auto mantissa_of = [&](double x, int exponent) {
    return std::int32_t(round_weight(x / std::ldexp(1.0, fixed::kActivationShift + exponent) / step, rounding)) * step;
  };
  while (e < fixed::kWeightExponentMax && std::abs(mantissa_of(max_abs, e)) > max_mantissa) ++e;
  g.exponent = r.exponent = e;
  r.unit_mv_per_step = std::ldexp(1.0, fixed::kActivationShift + e) / units_per_value;
  r.step_floor_mv_per_step = e < 0 ? std::ldexp(1.0, fixed::kActivationShift) / units_per_value : 0.0;

  double sum_sq_error = 0, sum_sq = 0;
  g.mantissas.reserve(units.size());
  for (double x : units) {
    std::int32_t m = mantissa_of(x, e);
    if (std::abs(m) > max_mantissa) {
      m = m > 0 ? max_mantissa : -max_mantissa;
      ++r.clipped;
    }
    if (m == 0 && x != 0) ++r.zeroed;
    g.mantissas.push_back(m);
    const double error = (fixed::weight_value(m, e) - x) / units_per_value;
    r.max_abs_error_mv_per_step = std::max(r.max_abs_error_mv_per_step, std::abs(error));
    sum_sq_error += error * error;
    sum_sq += (x / units_per_value) * (x / units_per_value);
  }
  r.relative_rms_error = sum_sq > 0 ? std::sqrt(sum_sq_error / sum_sq) : 0.0;
  return g;
}

std::int64_t column_worst_case(const std::vector<std::int32_t>& mantissas, int exponent, std::size_t rows, std::size_t cols) {
  std::int64_t worst = 0;
  for (std::size_t j = 0; j < cols; ++j) {
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < rows; ++i) sum += std::abs(mantissas[i * cols + j]);
    worst = std::max(worst, sum);
  }
  // The shift of the sum, in 64 bits: this is a bound, not a register.
  return exponent >= 0 ? worst << (fixed::kActivationShift + exponent) : (worst >> -exponent) << fixed::kActivationShift;
}

void require_weight_bits(const ResourceProfile& profile, const QuantiserOptions& o) {
  // Mantissas have at most 8 bits, whatever a profile made in code allows.
  const auto most = std::min<std::int64_t>(profile.synapses.max_weight_bits, fixed::kWeightMantissaBits);
  if (o.weight_bits < 1 || o.weight_bits > most)
    fail_parameter("weight_bits must be in 1 .. {} (profile '{}'), got {}", most, profile.name, o.weight_bits);
}

QuantisedDense quantise_dense(std::string name, const Eigen::MatrixXf& weights, double units_per_value,
                              const IntMatrix& delay_steps, const ResourceProfile& profile, const QuantiserOptions& o) {
  const auto rows = static_cast<std::size_t>(weights.rows()), cols = static_cast<std::size_t>(weights.cols());
  std::vector<double> units(rows * cols);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      units[i * cols + j] = double(weights(Eigen::Index(i), Eigen::Index(j))) * units_per_value;
  QuantisedDense d{{}, quantise_group(std::move(name), units, units_per_value, o.weight_bits, o.rounding)};
  QuantisedGroup& g = d.group;
  g.report.worst_case_step_input = column_worst_case(g.mantissas, g.exponent, rows, cols);
  d.synapses.mantissas.resize(Eigen::Index(rows), Eigen::Index(cols));
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) d.synapses.mantissas(Eigen::Index(i), Eigen::Index(j)) = g.mantissas[i * cols + j];
  d.synapses.exponent = g.exponent;
  d.synapses.weight_bits = o.weight_bits;
  d.synapses.delay_steps = delay_steps;
  for (Eigen::Index k = 0; k < delay_steps.size(); ++k)
    if (delay_steps.data()[k] > profile.neurons.max_axon_delay_steps)
      fail_parameter("input delay of {} steps exceeds the profile's {} axon-delay steps", delay_steps.data()[k],
                     profile.neurons.max_axon_delay_steps);
  return d;
}

}  // namespace neuroshard::hw
