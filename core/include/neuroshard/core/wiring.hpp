#pragma once
// How one projection connects: a connectivity description (models' Dense, Sparse, OneToOne, ...,
// hw's integer synapse groups) and, when it learns, its plasticity rule. Types are erased as in
// ModelSpec: core/ builds any wiring, code that knows the types reads them back.
#include <memory>
#include <optional>
#include <string_view>
#include <type_traits>
#include <typeindex>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/matrix_projection.hpp"
#include "neuroshard/core/projection_site.hpp"

namespace neuroshard {

// Optionally, connectivity that builds a MatrixProjection can be read back from one, so that a
// trained partition's spec holds the learned weights.
template <class C>
concept ReadableConnectivity = requires(const SynapseMatrix& matrix, const TimeGrid& time) {
  { C::read_back(matrix, time) } -> std::same_as<C>;
};

// Connectivity descriptions name themselves (C::name) in errors; others read as "connectivity".
template <class C>
constexpr std::string_view connectivity_name() {
  if constexpr (requires { C::name; })
    return C::name;
  else
    return "connectivity";
}

class Wiring {
 public:
  template <class Connectivity, class... Rule>
    requires(ConnectivitySpec<Connectivity, Rule...> && sizeof...(Rule) <= 1)
  static Wiring of(Connectivity connectivity, Rule... rule) {
    Wiring wiring;
    wiring.name_ = connectivity_name<Connectivity>();
    wiring.type_ = typeid(Connectivity);
    wiring.connectivity_ = std::make_shared<const Connectivity>(std::move(connectivity));
    if constexpr (sizeof...(Rule) == 1)
      wiring.set_rule<Connectivity>(std::move(rule)...);
    else
      wiring.build_ = [](const Wiring& self, const ProjectionSite& site) -> std::unique_ptr<ProjectionBase> {
        return self.connectivity<Connectivity>().build(site);
      };
    return wiring;
  }

  std::string_view name() const { return name_; }
  bool empty() const { return build_ == nullptr; }
  template <class C>
  bool is() const {
    return type_ == std::type_index(typeid(C));
  }
  template <class C>
  const C& connectivity() const {
    if (!is<C>()) fail_parameter("the projection's connectivity is '{}', not '{}'", name_, connectivity_name<C>());
    return *static_cast<const C*>(connectivity_.get());
  }
  bool plastic() const { return rule_ != nullptr; }
  template <class R>
  bool has_rule() const {
    return rule_type_ == std::type_index(typeid(R));
  }
  template <class R>
  const R& rule() const {
    if (!has_rule<R>()) fail_parameter("the projection ({}) has no rule of the type asked for", name_);
    return *static_cast<const R*>(rule_.get());
  }
  // The same connectivity, static: what a network with learning frozen for good is built from.
  Wiring without_rule() const {
    if (!plastic()) return *this;
    if (!without_rule_) fail_parameter("the projection's connectivity ({}) cannot be built without its rule", name_);
    return without_rule_(*this);
  }

  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const {
    if (empty()) fail_parameter("projection {} -> {} has no connectivity", site.source.name(), site.target.name());
    return build_(*this, site);
  }
  // This wiring with the weights `built` holds now, for a plastic wiring that can be read back;
  // otherwise itself (its weights have not changed).
  Wiring read_back(const ProjectionBase& built, const TimeGrid& time) const {
    return read_back_ ? read_back_(*this, built, time) : *this;
  }

 private:
  // The parts of of() that name the rule's type.
  template <class Connectivity, class Rule>
  void set_rule(Rule rule) {
    rule_type_ = typeid(Rule);
    rule_ = std::make_shared<const Rule>(std::move(rule));
    build_ = [](const Wiring& self, const ProjectionSite& site) -> std::unique_ptr<ProjectionBase> {
      return self.connectivity<Connectivity>().build(site, Rule(self.rule<Rule>()));
    };
    if constexpr (ConnectivitySpec<Connectivity>)
      without_rule_ = [](const Wiring& self) { return Wiring::of(self.connectivity<Connectivity>()); };
    if constexpr (ReadableConnectivity<Connectivity>)
      read_back_ = [](const Wiring& self, const ProjectionBase& built, const TimeGrid& time) {
        const auto* projection = dynamic_cast<const MatrixProjection<Rule>*>(&built);
        if (!projection)
          fail_parameter("projection {} -> {}: not the matrix projection its wiring built", built.source().name(),
                         built.target().name());
        Wiring learned = self;
        learned.connectivity_ = std::make_shared<const Connectivity>(Connectivity::read_back(projection->matrix(), time));
        return learned;
      };
  }

  using Build = std::unique_ptr<ProjectionBase> (*)(const Wiring&, const ProjectionSite&);
  using ReadBack = Wiring (*)(const Wiring&, const ProjectionBase&, const TimeGrid&);
  using WithoutRule = Wiring (*)(const Wiring&);
  std::string_view name_ = "none";
  std::type_index type_ = typeid(void), rule_type_ = typeid(void);
  std::shared_ptr<const void> connectivity_, rule_;
  Build build_ = nullptr;
  ReadBack read_back_ = nullptr;
  WithoutRule without_rule_ = nullptr;
};

}  // namespace neuroshard
