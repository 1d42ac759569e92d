#pragma once
// One expert, four interchangeable models behind one interface: the same network built into a
// partition from the reference float conductance model, the float current-based model it is
// mapped onto, the bit-accurate integer model of that, or (on programmable neurons) the
// bit-accurate integer conductance model. The caller owns the input population (a
// Poisson source, a spike list, ...) and reads spikes from the returned populations.
#include <optional>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/hw/conductance_quantiser.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/expert_network.hpp"
#include "neuroshard/hw/quantiser.hpp"

namespace neuroshard::hw {

enum class Backend {
  FloatConductance,  // models::LifCondAdaptive + LifCond, the reference
  FloatCurrent,      // FloatCompartment, at the hardware step
  FixedCurrent,      // FixedCompartment + integer synapses, bit-accurate
  FixedConductance,  // FixedConductanceCompartment + integer synapses, bit-accurate (programmable neurons)
};

const char* backend_name(Backend backend);

struct ExpertPopulations {
  PopulationBase& excitatory;  // named "exc"
  PopulationBase& inhibitory;  // named "inh"
  ProjectionBase& input;       // input -> excitatory
};

ExpertPopulations build_conductance_expert(Partition& partition, PopulationBase& input, const ExpertNetwork& expert);
ExpertPopulations build_current_expert(Partition& partition, PopulationBase& input, const CurrentExpert& expert);
ExpertPopulations build_fixed_expert(Partition& partition, PopulationBase& input, const FixedExpert& expert);
ExpertPopulations build_fixed_conductance_expert(Partition& partition, PopulationBase& input,
                                                 const FixedConductanceExpert& expert);

// One expert in every form.
struct ExpertForms {
  ExpertNetwork reference;
  CurrentExpert current;
  FixedExpert fixed;
  std::optional<FixedConductanceExpert> fixed_conductance;  // on profiles with programmable neurons

  double dt_ms(Backend backend) const { return backend == Backend::FloatConductance ? reference.dt_ms : current.dt_ms; }
};

// Builds the chosen form; the partition's step must be that form's (dt_ms(backend)).
ExpertPopulations build_expert(Partition& partition, PopulationBase& input, const ExpertForms& expert, Backend backend);

}  // namespace neuroshard::hw
