#pragma once
// One expert in every form, each a spec that Partition(spec) builds: the reference float
// conductance model, the float current-based model it is mapped onto, the bit-accurate integer
// model of that, or (on programmable neurons) the bit-accurate integer conductance model. Every
// form keeps the reference's populations ("input", "exc", "inh"), projections and monitors; the
// caller replaces the input population's model (a Poisson source, a spike list, ...).
#include <optional>
#include <string>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/conductance_quantiser.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/quantiser.hpp"

namespace neuroshard::hw {

enum class Backend {
  FloatConductance,  // models::LifCondAdaptive + LifCond, the reference
  FloatCurrent,      // FloatCompartment, at the hardware step
  FixedCurrent,      // FixedCompartment + integer synapses, bit-accurate
  FixedConductance,  // FixedConductanceCompartment + integer synapses, bit-accurate (programmable neurons)
};

const char* backend_name(Backend backend);

// An expert's spec and the name reports give it.
struct NamedExpert {
  std::string name;
  NetworkSpec spec;
};

struct ExpertForms {
  std::string name;
  NetworkSpec reference;
  CurrentForm current;
  FixedForm fixed;
  std::optional<FixedConductanceForm> fixed_conductance;  // on profiles with programmable neurons

  // The chosen form's spec; a ParameterError for a form this expert was not given.
  const NetworkSpec& spec(Backend backend) const;
  double dt_ms(Backend backend) const { return spec(backend).partition.dt_ms; }
  std::size_t inputs() const { return reference.population("input").size; }
  std::size_t excitatory_size() const { return reference.population("exc").size; }
};

// Every form of one expert on a profile, with the threshold limit of one core for all its
// excitatory neurons (compile() applies it per allocated core instead).
ExpertForms expert_forms(const NamedExpert& expert, const ResourceProfile& profile, const MappingOptions& mapping = {},
                         const QuantiserOptions& quantiser = {});

}  // namespace neuroshard::hw
