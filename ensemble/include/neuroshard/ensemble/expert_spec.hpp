#pragma once
// The expert's network, written once. Every expert the project runs is this spec: the ensemble's
// experts (from their configuration and trained state), the hardware layer's input, the
// benchmarks, the examples and the tests.
//   "input" (Poisson rates, or their expected drive) -> "exc" (dense, delays, trace STDP)
//   "exc" -> "inh" (one to one, "ge")      "inh" -> "exc" (all but self, "gi")
// with monitors 0 (spike counts of "exc") and 1 (first spikes of "exc").
#include <Eigen/Core>
#include <span>

#include "neuroshard/core/matrix_projection.hpp"
#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/core/partition.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"
#include "neuroshard/models/poisson_source.hpp"
#include "neuroshard/models/trace_stdp.hpp"

namespace neuroshard::ensemble {

// What an expert is made of apart from its trained state; the defaults are the reference's.
struct ExpertShape {
  std::size_t inputs = 784, excitatory = 400;  // and as many inhibitory neurons as excitatory ones
  models::LifCondAdaptive::Parameters exc{};
  models::LifCond::Parameters inh{};
  models::TraceStdp::Parameters stdp{};
  float w_exc_to_inh = 10.4f;  // added to the inhibitory neuron's ge
  float w_inh_to_exc = 17.0f;  // added to every other excitatory neuron's gi
};

enum class ExpertDrive {
  Spikes,         // Poisson spikes of the rates, through the delayed input synapses
  ExpectedDrive,  // the rates' expected conductance, every step (no delays, cannot learn)
};

// The spec of one expert with input synapses `input` (inputs x excitatory weights and delays)
// and, when given, each excitatory neuron's theta (mV). A plastic expert's input synapses carry
// trace STDP (learning then follows Partition::set_learning); a frozen one's are static.
NetworkSpec expert_spec(const ExpertShape& shape, const PartitionConfig& partition, const models::Dense& input,
                        std::span<const float> theta_mv = {}, ExpertDrive drive = ExpertDrive::Spikes,
                        bool plastic = true);

inline constexpr std::size_t kExpertCountMonitor = 0, kExpertFirstSpikeMonitor = 1;

// The typed parts of a partition built from a plastic expert_spec with ExpertDrive::Spikes.
struct ExpertParts {
  Population<models::PoissonSource>& input;
  Population<models::LifCondAdaptive>& exc;
  Population<models::LifCond>& inh;
  MatrixProjection<models::TraceStdp>& plastic;
  SpikeCountMonitor& counts;
  FirstSpikeMonitor& first_spikes;
};
ExpertParts expert_parts(Partition& partition);

}  // namespace neuroshard::ensemble
