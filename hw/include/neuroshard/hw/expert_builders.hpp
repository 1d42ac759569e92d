#pragma once
// One expert, three interchangeable models behind one interface: the same network built into a
// partition from the reference float conductance model, the float current-based model it is
// mapped onto, or the bit-accurate integer model. The caller owns the input population (a
// Poisson source, a spike list, ...) and reads spikes from the returned populations.
#include "neuroshard/core/partition.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/expert_network.hpp"
#include "neuroshard/hw/quantiser.hpp"

namespace neuroshard::hw {

enum class Backend {
  FloatConductance,  // models::LifCondAdaptive + LifCond, the reference
  FloatCurrent,      // CurrentCompartment, at the hardware step
  FixedCurrent,      // FixedCompartment + integer synapses, bit-accurate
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

// One expert in every form.
struct ExpertForms {
  ExpertNetwork reference;
  CurrentExpert current;
  FixedExpert fixed;

  double dt_ms(Backend backend) const { return backend == Backend::FloatConductance ? reference.dt_ms : current.dt_ms; }
};

// Builds the chosen form; the partition's step must be that form's (dt_ms(backend)).
ExpertPopulations build_expert(Partition& partition, PopulationBase& input, const ExpertForms& expert, Backend backend);

}  // namespace neuroshard::hw
