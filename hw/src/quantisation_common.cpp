#include "quantisation_common.hpp"

#include <algorithm>
#include <cmath>

#include "neuroshard/core/error.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/hw/twins.hpp"
#include "form_rewrite.hpp"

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

// --- The integer twins of the wirings (twins.hpp): one synapse group each, in the target's units.

namespace {

std::int64_t largest_input(const QuantisedGroup& g) {
  const auto largest = *std::max_element(g.mantissas.begin(), g.mantissas.end(),
                                         [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  return std::max<std::int64_t>(1, std::abs(fixed::synaptic_input(largest, g.exponent)));
}

// One weight for the whole group.
QuantisedGroup single_weight_group(float weight, const WiringContext& c) {
  const double units = double(weight) * c.units_per_weight;
  return quantise_group(c.name, std::span<const double>(&units, 1), c.units_per_weight, c.options.weight_bits,
                        c.options.rounding);
}

template <class C>
double delay_of(const C& own, const WiringContext& c) {
  return c.delays ? c.delays->connectivity<C>().delay_ms : own.delay_ms;
}

}  // namespace

double WiringTwins<models::Dense>::largest_weight(const models::Dense& c) {
  double largest = 0;
  for (Eigen::Index k = 0; k < c.weights.size(); ++k) largest = std::max(largest, std::abs(double(c.weights.data()[k])));
  return largest;
}

FixedGroup WiringTwins<models::Dense>::fixed(const models::Dense& dense, const WiringContext& c) {
  const Eigen::MatrixXf delays_ms = dense_delays_ms(c.delays ? c.delays->connectivity<models::Dense>() : dense);
  if (delays_ms.rows() != dense.weights.rows() || delays_ms.cols() != dense.weights.cols())
    fail_parameter("{}: the delays are {}x{}, the weights {}x{}", c.name, delays_ms.rows(), delays_ms.cols(),
                   dense.weights.rows(), dense.weights.cols());
  auto [synapses, group] =
      quantise_dense(c.name, dense.weights, c.units_per_weight, whole_steps(delays_ms, c.hw_dt_ms), c.profile, c.options);
  return {Wiring::of(std::move(synapses)), group.report, largest_input(group)};
}

double WiringTwins<models::OneToOne>::largest_weight(const models::OneToOne& c) { return double(std::abs(c.weight)); }

FixedGroup WiringTwins<models::OneToOne>::fixed(const models::OneToOne& one, const WiringContext& c) {
  QuantisedGroup g = single_weight_group(one.weight, c);
  g.report.worst_case_step_input = std::abs(fixed::synaptic_input(g.mantissas[0], g.exponent));
  return {Wiring::of(FixedOneToOne{g.mantissas[0], g.exponent, whole_steps(delay_of(one, c), c.hw_dt_ms)}), g.report,
          largest_input(g)};
}

double WiringTwins<models::AllToAllButSelf>::largest_weight(const models::AllToAllButSelf& c) {
  return double(std::abs(c.weight));
}

FixedGroup WiringTwins<models::AllToAllButSelf>::fixed(const models::AllToAllButSelf& all, const WiringContext& c) {
  QuantisedGroup g = single_weight_group(all.weight, c);
  // Every target but one's own receives from all the other sources.
  const std::size_t others = c.source_size - 1;
  g.report.worst_case_step_input = column_worst_case(std::vector<std::int32_t>(others, g.mantissas[0]), g.exponent, others, 1);
  return {Wiring::of(FixedAllToAllButSelf{g.mantissas[0], g.exponent, whole_steps(delay_of(all, c), c.hw_dt_ms)}),
          g.report, largest_input(g)};
}

}  // namespace neuroshard::hw
