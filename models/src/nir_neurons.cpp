// The NIR neuron models' phase functions. Built with -ffp-contract=off (models/CMakeLists.txt):
// each update is NIR's reference arithmetic operation for operation, without fused multiply-adds,
// so that a run gives the spikes of NIR's numpy reference.
#include "neuroshard/models/nir_neurons.hpp"

#include <string_view>
#include <utility>

#include "neuroshard/core/error.hpp"

namespace neuroshard::models {

namespace {

// Each parameter holds one value per neuron, as many as `r`; an optional one may be empty (zeros).
std::vector<double> per_neuron(std::string_view field, const std::vector<double>& values, std::size_t n,
                               bool optional = false) {
  if (values.empty() && optional) return std::vector<double>(n, 0.0);
  if (values.size() != n) fail_parameter("{} has {} values, expected {} (one per neuron, as r)", field, values.size(), n);
  return values;
}

std::vector<double> dt_over(std::string_view field, const std::vector<double>& tau, std::size_t n, double dt) {
  std::vector<double> out = per_neuron(field, tau, n);
  for (double& t : out) {
    require_positive(field, t);
    t = dt / t;
  }
  return out;
}

double step_in_units(const double dt_ms, const double time_unit_ms) {
  require_positive("time_unit_ms", time_unit_ms);
  return dt_ms / time_unit_ms;
}

nir_detail::Firing firing(const std::vector<double>& v_threshold, const std::vector<double>& v_reset, std::size_t n) {
  return {per_neuron("v_threshold", v_threshold, n), per_neuron("v_reset", v_reset, n, true)};
}

void require_neurons(std::size_t parameters, std::size_t n) {
  if (parameters != n) fail_parameter("the parameters are given for {} neurons, the population has {}", parameters, n);
}

}  // namespace

namespace nir_detail {

Membrane initial_membrane(std::size_t parameter_size, std::size_t n) {
  require_neurons(parameter_size, n);
  return {AlignedVector<double>(n, 0.0), AlignedVector<float>(n, 0.f)};
}

void collect_spikes(const Membrane& s, const Firing& f, std::vector<Index>& spikes) {
  for (std::size_t k = 0; k < s.v.size(); ++k)
    if (s.v[k] > f.v_threshold[k]) spikes.push_back(static_cast<Index>(k));
}

void reset_spiked(Membrane& s, const Firing& f, std::span<const Index> spiked) {
  for (Index k : spiked) s.v[k] = f.v_reset[k];
}

}  // namespace nir_detail

NirLif::Constants NirLif::derive(const Parameters& p, double dt_ms) {
  const std::size_t n = p.r.size();
  const double dt = step_in_units(dt_ms, p.time_unit_ms);
  return {dt_over("tau", p.tau, n, dt), p.r, per_neuron("v_leak", p.v_leak, n), per_neuron("bias", p.bias, n, true),
          firing(p.v_threshold, p.v_reset, n)};
}

void NirLif::integrate(State& s, const Constants& c, const StepContext&) {
  for (std::size_t k = 0; k < s.v.size(); ++k) {
    const double u = double(std::exchange(s.input[k], 0.f)) + c.bias[k];
    s.v[k] = s.v[k] + c.dt_over_tau[k] * (c.v_leak[k] - s.v[k] + c.r[k] * u);
  }
}

NirIf::Constants NirIf::derive(const Parameters& p, double dt_ms) {
  const std::size_t n = p.r.size();
  const double dt = step_in_units(dt_ms, p.time_unit_ms);
  std::vector<double> dt_r = p.r;
  for (double& r : dt_r) r = dt * r;
  return {std::move(dt_r), per_neuron("bias", p.bias, n, true), firing(p.v_threshold, p.v_reset, n)};
}

void NirIf::integrate(State& s, const Constants& c, const StepContext&) {
  for (std::size_t k = 0; k < s.v.size(); ++k) {
    const double u = double(std::exchange(s.input[k], 0.f)) + c.bias[k];
    s.v[k] = s.v[k] + c.dt_r[k] * u;
  }
}

NirCubaLif::Constants NirCubaLif::derive(const Parameters& p, double dt_ms) {
  const std::size_t n = p.r.size();
  const double dt = step_in_units(dt_ms, p.time_unit_ms);
  return {dt_over("tau_syn", p.tau_syn, n, dt), dt_over("tau_mem", p.tau_mem, n, dt), p.r,
          per_neuron("v_leak", p.v_leak, n), per_neuron("w_in", p.w_in, n), per_neuron("bias", p.bias, n, true),
          firing(p.v_threshold, p.v_reset, n)};
}

NirCubaLif::State NirCubaLif::initial_state(const Parameters& p, std::size_t n) {
  State s;
  static_cast<nir_detail::Membrane&>(s) = nir_detail::initial_membrane(p.r.size(), n);
  s.i.assign(n, 0.0);
  return s;
}

// v moves with the current of the step's start, I with the step's input (forward Euler).
void NirCubaLif::integrate(State& s, const Constants& c, const StepContext&) {
  for (std::size_t k = 0; k < s.v.size(); ++k) {
    const double u = double(std::exchange(s.input[k], 0.f)) + c.bias[k];
    const double i_old = s.i[k];
    s.i[k] = i_old + c.dt_over_tau_syn[k] * (-i_old + c.w_in[k] * u);
    s.v[k] = s.v[k] + c.dt_over_tau_mem[k] * (c.v_leak[k] - s.v[k] + c.r[k] * i_old);
  }
}

NirLi::Constants NirLi::derive(const Parameters& p, double dt_ms) {
  const std::size_t n = p.r.size();
  const double dt = step_in_units(dt_ms, p.time_unit_ms);
  return {dt_over("tau", p.tau, n, dt), p.r, per_neuron("v_leak", p.v_leak, n), per_neuron("bias", p.bias, n, true)};
}

void NirLi::integrate(State& s, const Constants& c, const StepContext&) {
  for (std::size_t k = 0; k < s.v.size(); ++k) {
    const double u = double(std::exchange(s.input[k], 0.f)) + c.bias[k];
    s.v[k] = s.v[k] + c.dt_over_tau[k] * (c.v_leak[k] - s.v[k] + c.r[k] * u);
  }
}

}  // namespace neuroshard::models
