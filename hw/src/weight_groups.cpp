#include "weight_groups.hpp"

#include <algorithm>
#include <cmath>

#include "neuroshard/hw/fixed_arithmetic.hpp"

namespace neuroshard::hw {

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
    const double error = (fixed::scaled_weight(m, e) - x) / units_per_value;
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
    for (std::size_t i = 0; i < rows; ++i) sum += std::abs(fixed::scaled_weight(mantissas[i * cols + j], exponent));
    worst = std::max(worst, sum);
  }
  return worst;
}

}  // namespace neuroshard::hw
