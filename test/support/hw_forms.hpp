#pragma once
// Hand-made and synthetic experts as specs, and the forms the hardware layer rewrites them into,
// read back into the parts of the expert's shape ("input" -> "exc" dense, "exc" -> "inh" one to
// one, "inh" -> "exc" all but self) so that tests name what they check.
#include <string>

#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/hw/conductance_quantiser.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/expert_network.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_conductance_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/hw/float_compartment.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/models/poisson_source.hpp"

namespace neuroshard::test_support {

// The spec of an expert given as data (hand-made, or hw::synthetic_expert), learning frozen:
// written by the one expert spec.
inline NetworkSpec hw_expert_spec(const hw::ExpertNetwork& e) {
  ensemble::ExpertShape shape;
  shape.inputs = e.inputs();
  shape.excitatory = e.excitatory_size();
  shape.exc = e.excitatory;
  shape.inh = e.inhibitory;
  shape.w_exc_to_inh = e.excitatory_to_inhibitory;
  shape.w_inh_to_exc = e.inhibitory_to_excitatory;
  return ensemble::expert_spec(shape, {.dt_ms = e.dt_ms}, models::Dense{e.input_weights, e.input_delays_ms}, e.theta_mv,
                               ensemble::ExpertDrive::Spikes, false);
}

inline hw::NamedExpert named_expert(const hw::ExpertNetwork& e) { return {e.name, hw_expert_spec(e)}; }

inline hw::IntMatrix delay_steps(const models::Dense& dense, double dt_ms) {
  hw::IntMatrix steps(dense.delays_ms.rows(), dense.delays_ms.cols());
  for (Eigen::Index i = 0; i < steps.rows(); ++i)
    for (Eigen::Index j = 0; j < steps.cols(); ++j)
      steps(i, j) = static_cast<std::int32_t>(std::llround(dense.delays_ms(i, j) / dt_ms));
  return steps;
}

// The float-current form's parts.
struct CurrentParts {
  std::string name;
  double dt_ms = 0;
  hw::FloatCompartment::Parameters excitatory, inhibitory;
  Eigen::MatrixXf input_weights;  // inputs x excitatory, mV per step
  hw::IntMatrix input_delay_steps;
  float excitatory_to_inhibitory = 0, inhibitory_to_excitatory = 0;
  hw::MappingReport report;
};

inline CurrentParts current_parts(const hw::CurrentForm& form) {
  const NetworkSpec& s = form.spec;
  CurrentParts c;
  c.dt_ms = s.partition.dt_ms;
  c.excitatory = s.population("exc").model.parameters<hw::FloatCompartment>();
  c.inhibitory = s.population("inh").model.parameters<hw::FloatCompartment>();
  const auto& input = s.projection("input", "exc", "a_in").wiring.connectivity<models::Dense>();
  c.input_weights = input.weights;
  c.input_delay_steps = delay_steps(input, c.dt_ms);
  c.excitatory_to_inhibitory = s.projection("exc", "inh", "a_in").wiring.connectivity<models::OneToOne>().weight;
  c.inhibitory_to_excitatory = s.projection("inh", "exc", "a_in").wiring.connectivity<models::AllToAllButSelf>().weight;
  c.report = form.report;
  return c;
}

// A float-current network written by hand from its parts (the report is not part of it).
inline NetworkSpec current_spec(const CurrentParts& c) {
  NetworkSpec s;
  s.partition.dt_ms = c.dt_ms;
  const auto inputs = std::size_t(c.input_weights.rows()), excitatory = std::size_t(c.input_weights.cols());
  s.add_population<models::PoissonSource>("input", inputs);
  s.add_population<hw::FloatCompartment>("exc", excitatory, c.excitatory);
  s.add_population<hw::FloatCompartment>("inh", excitatory, c.inhibitory);
  const Eigen::MatrixXf delays_ms = c.input_delay_steps.cast<float>() * float(c.dt_ms);
  s.connect("input", "exc", "a_in", models::Dense{c.input_weights, delays_ms});
  s.connect("exc", "inh", "a_in", models::OneToOne{c.excitatory_to_inhibitory});
  s.connect("inh", "exc", "a_in", models::AllToAllButSelf{c.inhibitory_to_excitatory});
  return s;
}

// The integer forms' parts.
template <class Compartment, class Report>
struct FixedParts {
  double dt_ms = 0;
  typename Compartment::Parameters excitatory, inhibitory;
  hw::FixedDense input;
  hw::FixedOneToOne excitatory_to_inhibitory;
  hw::FixedAllToAllButSelf inhibitory_to_excitatory;
  Report report;
};
using FixedCurrentParts = FixedParts<hw::FixedCompartment, hw::QuantisationReport>;
using FixedConductanceParts = FixedParts<hw::FixedConductanceCompartment, hw::ConductanceQuantisationReport>;

template <class Compartment, class Report, class Form>
FixedParts<Compartment, Report> fixed_parts(const Form& form) {
  const NetworkSpec& s = form.spec;
  FixedParts<Compartment, Report> f;
  f.dt_ms = s.partition.dt_ms;
  f.excitatory = s.population("exc").model.template parameters<Compartment>();
  f.inhibitory = s.population("inh").model.template parameters<Compartment>();
  f.input = s.projection("input", "exc").wiring.template connectivity<hw::FixedDense>();
  f.excitatory_to_inhibitory = s.projection("exc", "inh").wiring.template connectivity<hw::FixedOneToOne>();
  f.inhibitory_to_excitatory = s.projection("inh", "exc").wiring.template connectivity<hw::FixedAllToAllButSelf>();
  f.report = form.report;
  return f;
}

inline FixedCurrentParts fixed_parts(const hw::FixedForm& form) {
  return fixed_parts<hw::FixedCompartment, hw::QuantisationReport>(form);
}
inline FixedConductanceParts fixed_parts(const hw::FixedConductanceForm& form) {
  return fixed_parts<hw::FixedConductanceCompartment, hw::ConductanceQuantisationReport>(form);
}

}  // namespace neuroshard::test_support
