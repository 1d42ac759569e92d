#include "neuroshard/hw/expert_builders.hpp"

#include <cmath>

#include "neuroshard/hw/float_compartment.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_conductance_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"

namespace neuroshard::hw {

namespace {

void require_step(const Partition& partition, double dt_ms, std::string_view what) {
  if (std::abs(partition.time().dt_ms() - dt_ms) > 1e-12)
    fail_parameter("the {} expert runs at dt = {} ms, but the partition's step is {} ms", what, dt_ms,
                   partition.time().dt_ms());
}

void require_inputs(const PopulationBase& input, std::size_t expected) {
  if (input.size() != expected)
    fail_parameter("input population '{}' has {} neurons, the expert expects {}", input.name(), input.size(), expected);
}

}  // namespace

const char* backend_name(Backend backend) {
  switch (backend) {
    case Backend::FloatConductance: return "float_conductance";
    case Backend::FloatCurrent: return "float_current";
    case Backend::FixedCurrent: return "fixed_current";
    case Backend::FixedConductance: return "fixed_conductance";
  }
  return "unknown";
}

ExpertPopulations build_conductance_expert(Partition& partition, PopulationBase& input, const ExpertNetwork& e) {
  e.validate();
  require_step(partition, e.dt_ms, "conductance");
  require_inputs(input, e.inputs());
  auto& exc = partition.add_population<models::LifCondAdaptive>("exc", e.excitatory_size(), e.excitatory);
  auto& inh = partition.add_population<models::LifCond>("inh", e.excitatory_size(), e.inhibitory);
  for (Index i = 0; i < e.theta_mv.size(); ++i) exc.state().set_theta(i, e.theta_mv[i]);
  auto& projection = partition.connect(input, exc, "ge", models::Dense{e.input_weights, e.input_delays_ms});
  partition.connect(exc, inh, "ge", models::OneToOne{e.excitatory_to_inhibitory});
  partition.connect(inh, exc, "gi", models::AllToAllButSelf{e.inhibitory_to_excitatory});
  return {exc, inh, projection};
}

ExpertPopulations build_current_expert(Partition& partition, PopulationBase& input, const CurrentExpert& e) {
  require_step(partition, e.dt_ms, "current-based");
  require_inputs(input, e.inputs());
  auto& exc = partition.add_population<FloatCompartment>("exc", e.excitatory_size(), e.excitatory);
  auto& inh = partition.add_population<FloatCompartment>("inh", e.excitatory_size(), e.inhibitory);
  const Eigen::MatrixXf delays_ms = e.input_delay_steps.cast<float>() * float(e.dt_ms);
  auto& projection = partition.connect(input, exc, "a_in", models::Dense{e.input_weights, delays_ms});
  partition.connect(exc, inh, "a_in", models::OneToOne{e.excitatory_to_inhibitory});
  partition.connect(inh, exc, "a_in", models::AllToAllButSelf{e.inhibitory_to_excitatory});
  return {exc, inh, projection};
}

ExpertPopulations build_fixed_expert(Partition& partition, PopulationBase& input, const FixedExpert& e) {
  require_step(partition, e.dt_ms, "fixed-point");
  require_inputs(input, e.inputs());
  auto& exc = partition.add_population<FixedCompartment>("exc", e.excitatory_size(), e.excitatory);
  auto& inh = partition.add_population<FixedCompartment>("inh", e.excitatory_size(), e.inhibitory);
  auto& projection = partition.connect(input, exc, "a_in", e.input);
  partition.connect(exc, inh, "a_in", e.excitatory_to_inhibitory);
  partition.connect(inh, exc, "a_in", e.inhibitory_to_excitatory);
  return {exc, inh, projection};
}

ExpertPopulations build_fixed_conductance_expert(Partition& partition, PopulationBase& input,
                                                 const FixedConductanceExpert& e) {
  require_step(partition, e.dt_ms, "fixed-point conductance");
  require_inputs(input, e.inputs());
  auto& exc = partition.add_population<FixedConductanceCompartment>("exc", e.excitatory_size(), e.excitatory);
  auto& inh = partition.add_population<FixedConductanceCompartment>("inh", e.excitatory_size(), e.inhibitory);
  auto& projection = partition.connect(input, exc, "ge", e.input);
  partition.connect(exc, inh, "ge", e.excitatory_to_inhibitory);
  partition.connect(inh, exc, "gi", e.inhibitory_to_excitatory);
  return {exc, inh, projection};
}

ExpertPopulations build_expert(Partition& partition, PopulationBase& input, const ExpertForms& e, Backend backend) {
  switch (backend) {
    case Backend::FloatConductance: return build_conductance_expert(partition, input, e.reference);
    case Backend::FloatCurrent: return build_current_expert(partition, input, e.current);
    case Backend::FixedConductance:
      if (!e.fixed_conductance)
        fail_parameter("expert '{}' has no fixed-point conductance model: it needs a profile with programmable neurons",
                       e.reference.name);
      return build_fixed_conductance_expert(partition, input, *e.fixed_conductance);
    case Backend::FixedCurrent: break;
  }
  return build_fixed_expert(partition, input, e.fixed);
}

}  // namespace neuroshard::hw
