#pragma once
// A neuron model and its parameters as data. The type is erased so that core/ can hold and build
// any model without naming it; code that knows a model reads its parameters back with
// parameters<M>(), and rewrites a network model by model (for example into its fixed-point twin).
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <typeindex>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/population.hpp"

namespace neuroshard {

// Optionally, a model lists the per-neuron variables that learning changes (theta, ...): a spec
// read back from a trained partition keeps their values, and a partition built from it gets them.
template <class M>
concept LearningModel = NeuronModel<M> && requires {
  { M::learned } -> std::convertible_to<std::span<const std::string_view>>;
};

class ModelSpec {
 public:
  template <NeuronModel M>
  static ModelSpec of(const typename M::Parameters& parameters = {}) {
    ModelSpec spec;
    spec.name_ = M::name;
    spec.type_ = typeid(M);
    spec.parameters_ = std::make_shared<const typename M::Parameters>(parameters);
    if constexpr (LearningModel<M>) spec.learned_ = M::learned;
    spec.instantiate_ = [](const ModelSpec& self, std::string name, std::size_t size,
                           double dt_ms) -> std::unique_ptr<PopulationBase> {
      return std::make_unique<Population<M>>(std::move(name), size, self.parameters<M>(), dt_ms);
    };
    return spec;
  }

  std::string_view name() const { return name_; }
  bool empty() const { return instantiate_ == nullptr; }
  template <NeuronModel M>
  bool is() const {
    return type_ == std::type_index(typeid(M));
  }
  // The parameters, if the spec holds model M; a ParameterError naming both models otherwise.
  template <NeuronModel M>
  const typename M::Parameters& parameters() const {
    if (!is<M>()) fail_parameter("the population's model is '{}', not '{}'", name_, M::name);
    return *static_cast<const typename M::Parameters*>(parameters_.get());
  }
  std::span<const std::string_view> learned() const { return learned_; }

  std::unique_ptr<PopulationBase> instantiate(std::string name, std::size_t size, double dt_ms) const {
    if (empty()) fail_parameter("population '{}' has no model", name);
    return instantiate_(*this, std::move(name), size, dt_ms);
  }

 private:
  using Instantiate = std::unique_ptr<PopulationBase> (*)(const ModelSpec&, std::string, std::size_t, double);
  std::string_view name_ = "none";
  std::type_index type_ = typeid(void);
  std::shared_ptr<const void> parameters_;  // immutable, so copies of a spec share it
  std::span<const std::string_view> learned_{};
  Instantiate instantiate_ = nullptr;
};

}  // namespace neuroshard
