#pragma once
// The anatomy every neuron model shares (after NEST's Parameters/State/Variables): a model is a
// type with nested Parameters, State (structure of arrays) and Constants (derived once from the
// parameters and dt), and static functions for the three phases of a step. The engine never
// names a model: anything that satisfies this concept can be put into a partition.
#include <array>
#include <concepts>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/spike_history.hpp"
#include "neuroshard/core/step_context.hpp"

namespace neuroshard {

template <class M>
concept NeuronModel =
    requires(const typename M::Parameters& parameters, typename M::State& state, const typename M::State& cstate,
             const typename M::Constants& constants, const StepContext& ctx, std::vector<Index>& spikes,
             std::span<const Index> spiked, std::size_t n) {
      { M::name } -> std::convertible_to<std::string_view>;
      // Names of the inputs projections can add into (conductances, currents) ...
      { M::ports } -> std::convertible_to<std::span<const std::string_view>>;
      // ... and of the per-neuron values monitors can read.
      { M::variables } -> std::convertible_to<std::span<const std::string_view>>;
      // Validates the parameters (throws ParameterError naming the bad one) and derives constants.
      { M::derive(parameters, ctx.dt_ms) } -> std::same_as<typename M::Constants>;
      { M::initial_state(parameters, n) } -> std::same_as<typename M::State>;
      M::integrate(state, constants, ctx);
      M::threshold(state, constants, ctx, spikes);
      M::reset(state, constants, ctx, spiked);
      { M::port(state, std::size_t{}) } -> std::same_as<float*>;
      { M::read(cstate, std::size_t{}, Index{}) } -> std::convertible_to<double>;
    };

// Optionally, a model can advance a quiet stretch (no input, no spike) in closed form, which
// Partition::run_relaxed uses for rests. quiet(state, constants, ctx, steps) says whether the next
// `steps` steps without input leave every neuron silent, with what its input ports still hold
// too small to matter; relax(state, constants, ctx, steps) then advances them at once.
template <class M>
concept RelaxableModel =
    NeuronModel<M> && requires(typename M::State& state, const typename M::State& cstate,
                               const typename M::Constants& constants, const StepContext& ctx, Step steps) {
      { M::quiet(cstate, constants, ctx, steps) } -> std::same_as<bool>;
      M::relax(state, constants, ctx, steps);
    };

// Optionally, a model lets some variables be set per neuron (a spec's NeuronValues, for example a
// trained theta): write(state, variable, neuron, value) returns false for a variable it does not
// let be written.
template <class M>
concept WritableModel = NeuronModel<M> && requires(typename M::State& state, double value) {
  { M::write(state, std::size_t{}, Index{}, value) } -> std::same_as<bool>;
};

}  // namespace neuroshard
