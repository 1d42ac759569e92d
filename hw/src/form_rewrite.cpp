#include "form_rewrite.hpp"

#include <cmath>

#include "neuroshard/core/error.hpp"

namespace neuroshard::hw {

std::string report_name(std::string_view population) {
  if (population == "exc") return "excitatory";
  if (population == "inh") return "inhibitory";
  return std::string(population);
}

bool is_source(const NetworkSpec& spec, std::string_view population) {
  for (const auto& j : spec.projections)
    if (j.target == population) return false;
  return true;
}

NetworkSpec empty_form(const NetworkSpec& reference, double dt_ms) {
  NetworkSpec form;
  form.partition = reference.partition;
  form.partition.dt_ms = dt_ms;
  form.monitors = reference.monitors;
  return form;
}

void keep_source(const NetworkSpec& reference, const PopulationSpec& population, std::string_view form,
                 NetworkSpec& out) {
  if (!is_source(reference, population.name))
    fail_parameter("population '{}': its model '{}' has no {} twin (hw/twins.hpp lists the models that have one)",
                   population.name, population.model.name(), form);
  out.add(population);
}

Eigen::MatrixXf dense_delays_ms(const models::Dense& dense) {
  if (dense.delays_ms.size() > 0) return dense.delays_ms;
  return Eigen::MatrixXf::Constant(dense.weights.rows(), dense.weights.cols(), static_cast<float>(dense.delay_ms));
}

std::int32_t whole_steps(double delay_ms, double dt_ms) {
  return static_cast<std::int32_t>(std::llround(delay_ms / dt_ms));
}

IntMatrix whole_steps(const Eigen::MatrixXf& delays_ms, double dt_ms) {
  IntMatrix steps(delays_ms.rows(), delays_ms.cols());
  for (Eigen::Index i = 0; i < delays_ms.rows(); ++i)
    for (Eigen::Index j = 0; j < delays_ms.cols(); ++j) steps(i, j) = whole_steps(delays_ms(i, j), dt_ms);
  return steps;
}

}  // namespace neuroshard::hw
