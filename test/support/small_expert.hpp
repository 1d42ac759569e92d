#pragma once
// A small expert of the reference's shape, for tests that compare two runs of one network bit for
// bit: 64 Poisson inputs -> 16 adaptive conductance LIF neurons <-> 16 LIF neurons (one to one
// excitation, lateral inhibition), trace STDP on the input projection.
#include <Eigen/Core>
#include <cstdint>

#include "neuroshard/models/all.hpp"

namespace neuroshard::test_support {

// Input weights U[0, 0.6) and delays U[0, 3) ms: one per synapse, or one per input (each row of
// delays constant) with per_source_delays.
inline models::Dense small_expert_input(std::uint64_t seed, std::uint64_t key, bool per_source_delays) {
  RandomStream rng(seed, {key});
  Eigen::MatrixXf w(64, 16), d(64, 16);
  for (Eigen::Index k = 0; k < w.size(); ++k) w(k) = float(0.6 * rng.uniform());
  if (per_source_delays)
    for (Eigen::Index i = 0; i < d.rows(); ++i) d.row(i).setConstant(float(3.0 * rng.uniform()));
  else
    for (Eigen::Index k = 0; k < d.size(); ++k) d(k) = float(3.0 * rng.uniform());
  return {w, d};
}

struct SmallExpert {
  static constexpr Index kInputs = 64, kNeurons = 16;

  Partition partition;
  Population<models::PoissonSource>& input;
  Population<models::LifCondAdaptive>& exc;
  Population<models::LifCond>& inh;
  MatrixProjection<models::TraceStdp>& plastic;

  // The partition's max_delay_ms must hold the input delays (4 ms does).
  SmallExpert(const PartitionConfig& config, const models::Dense& input_synapses,
              const models::TraceStdp::Parameters& stdp = {})
      : partition(config),
        input(partition.add_population<models::PoissonSource>("input", kInputs)),
        exc(partition.add_population<models::LifCondAdaptive>("exc", kNeurons)),
        inh(partition.add_population<models::LifCond>("inh", kNeurons)),
        plastic(partition.connect(input, exc, "ge", input_synapses, models::TraceStdp{stdp})) {
    partition.connect(exc, inh, "ge", models::OneToOne{10.4f});
    partition.connect(inh, exc, "gi", models::AllToAllButSelf{17.0f});
  }
};

}  // namespace neuroshard::test_support
