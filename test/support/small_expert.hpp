#pragma once
// A small expert (ensemble::expert_spec), for tests that compare two runs of one network bit for
// bit: 64 Poisson inputs -> 16 adaptive conductance LIF neurons <-> 16 LIF neurons (one to one
// excitation, lateral inhibition), trace STDP on the input projection.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "neuroshard/ensemble/expert_spec.hpp"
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
  ensemble::ExpertParts parts;
  Population<models::PoissonSource>& input;
  Population<models::LifCondAdaptive>& exc;
  Population<models::LifCond>& inh;
  MatrixProjection<models::TraceStdp>& plastic;

  // The partition's max_delay_ms must hold the input delays (4 ms does).
  SmallExpert(const PartitionConfig& config, const models::Dense& input_synapses,
              const models::TraceStdp::Parameters& stdp = {})
      : partition(ensemble::expert_spec({.inputs = kInputs, .excitatory = kNeurons, .stdp = stdp}, config,
                                        input_synapses)),
        parts(ensemble::expert_parts(partition)),
        input(parts.input),
        exc(parts.exc),
        inh(parts.inh),
        plastic(parts.plastic) {}
};

// Presentations that switch learning while spikes are in flight, for tests that compare two
// delivery paths: each presentation normalises the input weights, shows `rates`, and toggles
// learning at each of `toggles` (the input turns off at `input_off` instead), stepped one step a
// call or run from one toggle to the next; the rates rotate by `rotate_by` between presentations.
struct ToggledPresentations {
  std::vector<float> rates;
  std::vector<Step> toggles;
  Step input_off;
  int presentations = 4;
  int starts_with_learning_off = 1;  // the index of the presentation that starts with learning off
  std::ptrdiff_t rotate_by = 3;
  double normalise_to = 40.0;
};

inline void run_toggled(SmallExpert& expert, ToggledPresentations schedule, bool step_by_step) {
  for (int presentation = 0; presentation < schedule.presentations; ++presentation) {
    models::normalise_incoming(expert.plastic.matrix(), schedule.normalise_to);
    expert.input.state().set_rates(schedule.rates);
    bool learning = presentation != schedule.starts_with_learning_off;
    Step s = 0;
    for (Step toggle : schedule.toggles) {
      expert.partition.set_learning(learning);
      if (step_by_step)
        for (; s < toggle; ++s) expert.partition.step();
      else
        expert.partition.run_steps(toggle - std::exchange(s, toggle));
      if (toggle == schedule.input_off)
        expert.input.state().set_all(0.f);
      else
        learning = !learning;
    }
    std::rotate(schedule.rates.begin(), schedule.rates.begin() + schedule.rotate_by, schedule.rates.end());
  }
}

}  // namespace neuroshard::test_support
