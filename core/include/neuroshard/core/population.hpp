#pragma once
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/core/spike_history.hpp"
#include "neuroshard/core/step_context.hpp"

namespace neuroshard {

// A group of neurons of one model. The partition drives it through the virtual phase functions
// (one call per population per phase per step); the per-neuron loops live in the model.
class PopulationBase {
 public:
  PopulationBase(std::string name, std::size_t size) : name_(std::move(name)), size_(size) {
    if (size == 0) fail_parameter("population '{}': size must be > 0, got 0", name_);
  }
  PopulationBase(const PopulationBase&) = delete;
  PopulationBase& operator=(const PopulationBase&) = delete;
  virtual ~PopulationBase() = default;

  const std::string& name() const { return name_; }
  std::size_t size() const { return size_; }
  virtual std::string_view model_name() const = 0;

  virtual void integrate(const StepContext& ctx) = 0;
  virtual void threshold(const StepContext& ctx) = 0;  // fills spikes()
  virtual void reset(const StepContext& ctx) = 0;      // resets the neurons in spikes()
  // Closed-form advance over a quiet stretch (RelaxableModel); a model without it is never quiet.
  virtual bool quiet(const StepContext& ctx, Step steps) const = 0;
  virtual void relax(const StepContext& ctx, Step steps) = 0;

  // Pointer to the per-neuron input array called `port`; error naming the model's ports otherwise.
  virtual float* input(std::string_view port) = 0;
  // Index of a monitorable variable and its value for one neuron.
  virtual std::size_t variable_index(std::string_view variable) const = 0;
  virtual double read(std::size_t variable, Index neuron) const = 0;
  // Sets one neuron's value of a variable the model lets be written (WritableModel).
  virtual void write(std::size_t variable, Index neuron, double value) = 0;

  std::span<const Index> spikes() const { return spikes_; }
  const SpikeHistory& history() const { return history_; }
  void require_history(std::size_t depth) { history_.set_depth(depth); }
  void store_spikes(Step t) { history_.store(t, spikes_); }

 protected:
  std::vector<Index> spikes_;

 private:
  std::string name_;
  std::size_t size_;
  SpikeHistory history_;
};

template <class Names>
std::size_t find_name(const Names& names, std::string_view wanted, std::string_view what, std::string_view model,
                      std::string_view population) {
  for (std::size_t i = 0; i < std::size(names); ++i)
    if (names[i] == wanted) return i;
  std::string known;
  for (auto n : names) known += (known.empty() ? "" : ", ") + std::string(n);
  fail_parameter("population '{}' ({}) has no {} '{}'; expected one of: {}", population, model, what, wanted, known);
}

template <NeuronModel M>
class Population final : public PopulationBase {
 public:
  using Model = M;
  using Parameters = typename M::Parameters;
  using State = typename M::State;
  using Constants = typename M::Constants;

  Population(std::string name, std::size_t size, const Parameters& parameters, double dt_ms)
      : PopulationBase(std::move(name), size),
        parameters_(parameters),
        constants_(derive_named(parameters, dt_ms)),
        state_(M::initial_state(parameters, size)) {
    spikes_.reserve(size);
  }

  std::string_view model_name() const override { return M::name; }
  const Parameters& parameters() const { return parameters_; }
  const Constants& constants() const { return constants_; }
  State& state() { return state_; }
  const State& state() const { return state_; }

  void integrate(const StepContext& ctx) override { M::integrate(state_, constants_, ctx); }
  void threshold(const StepContext& ctx) override {
    spikes_.clear();
    M::threshold(state_, constants_, ctx, spikes_);
  }
  void reset(const StepContext& ctx) override { M::reset(state_, constants_, ctx, spikes_); }
  bool quiet(const StepContext& ctx, Step steps) const override {
    if constexpr (RelaxableModel<M>)
      return M::quiet(state_, constants_, ctx, steps);
    else
      return false;
  }
  void relax(const StepContext& ctx, Step steps) override {
    if constexpr (RelaxableModel<M>) {
      M::relax(state_, constants_, ctx, steps);
      spikes_.clear();
    } else {
      fail_parameter("population '{}' ({}): the model cannot relax in closed form", name(), M::name);
    }
  }

  float* input(std::string_view port) override {
    return M::port(state_, find_name(M::ports, port, "input port", M::name, name()));
  }
  std::size_t variable_index(std::string_view variable) const override {
    return find_name(M::variables, variable, "variable", M::name, name());
  }
  double read(std::size_t variable, Index neuron) const override { return M::read(state_, variable, neuron); }
  void write(std::size_t variable, Index neuron, double value) override {
    if constexpr (WritableModel<M>) {
      if (M::write(state_, variable, neuron, value)) return;
    }
    fail_parameter("population '{}' ({}): variable '{}' cannot be written", name(), M::name, M::variables[variable]);
  }

 private:
  Constants derive_named(const Parameters& parameters, double dt_ms) const {
    try {
      return M::derive(parameters, dt_ms);
    } catch (const ParameterError& e) {
      throw ParameterError(fmt::format("population '{}' ({}): {}", name(), M::name, e.what()));
    }
  }

  Parameters parameters_;
  Constants constants_;
  State state_;
};

}  // namespace neuroshard
