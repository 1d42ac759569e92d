#pragma once
// Model and rule parameters as Python keyword arguments: one table per Parameters struct names
// its fields, so that keywords are checked (an unknown one is refused with the list of known
// ones) and a struct reads back as a dict.
#include <array>
#include <string>
#include <string_view>
#include <variant>

#include "bindings.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/models/integration.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"
#include "neuroshard/models/lif_curr.hpp"
#include "neuroshard/models/poisson_source.hpp"
#include "neuroshard/models/trace_stdp.hpp"

namespace neuroshard::python {

template <class P>
struct Field {
  const char* name;
  std::variant<double P::*, models::Integration P::*, models::PreTermSign P::*> member;
};

template <class P>
struct ParameterTable;  // static constexpr std::array<Field<P>, N> fields

template <>
struct ParameterTable<models::LifCondAdaptive::Parameters> {
  using P = models::LifCondAdaptive::Parameters;
  static constexpr std::array<Field<P>, 17> fields{{
      {"e_rest_mv", &P::e_rest_mv},
      {"v_reset_mv", &P::v_reset_mv},
      {"v_thresh_mv", &P::v_thresh_mv},
      {"theta_offset_mv", &P::theta_offset_mv},
      {"e_exc_mv", &P::e_exc_mv},
      {"e_inh_mv", &P::e_inh_mv},
      {"tau_m_ms", &P::tau_m_ms},
      {"tau_ge_ms", &P::tau_ge_ms},
      {"tau_gi_ms", &P::tau_gi_ms},
      {"refractory_ms", &P::refractory_ms},
      {"v_init_mv", &P::v_init_mv},
      {"theta_init_mv", &P::theta_init_mv},
      {"theta_plus_mv", &P::theta_plus_mv},
      {"tau_theta_ms", &P::tau_theta_ms},
      {"timer_rate", &P::timer_rate},
      {"timer_threshold_ms", &P::timer_threshold_ms},
      {"conductances", &P::conductances},
  }};
};

template <>
struct ParameterTable<models::LifCond::Parameters> {
  using P = models::LifCond::Parameters;
  static constexpr std::array<Field<P>, 11> fields{{
      {"e_rest_mv", &P::e_rest_mv},
      {"v_reset_mv", &P::v_reset_mv},
      {"v_thresh_mv", &P::v_thresh_mv},
      {"e_exc_mv", &P::e_exc_mv},
      {"e_inh_mv", &P::e_inh_mv},
      {"tau_m_ms", &P::tau_m_ms},
      {"tau_ge_ms", &P::tau_ge_ms},
      {"tau_gi_ms", &P::tau_gi_ms},
      {"refractory_ms", &P::refractory_ms},
      {"v_init_mv", &P::v_init_mv},
      {"conductances", &P::conductances},
  }};
};

template <>
struct ParameterTable<models::LifCurr::Parameters> {
  using P = models::LifCurr::Parameters;
  static constexpr std::array<Field<P>, 11> fields{{
      {"e_rest_mv", &P::e_rest_mv},
      {"v_reset_mv", &P::v_reset_mv},
      {"v_thresh_mv", &P::v_thresh_mv},
      {"tau_m_ms", &P::tau_m_ms},
      {"r_m_mohm", &P::r_m_mohm},
      {"tau_syn_ms", &P::tau_syn_ms},
      {"i_offset_na", &P::i_offset_na},
      {"refractory_ms", &P::refractory_ms},
      {"v_init_mv", &P::v_init_mv},
      {"membrane", &P::membrane},
      {"synapse", &P::synapse},
  }};
};

template <>
struct ParameterTable<models::PoissonSource::Parameters> {
  using P = models::PoissonSource::Parameters;
  static constexpr std::array<Field<P>, 1> fields{{{"initial_rate_hz", &P::initial_rate_hz}}};
};

template <>
struct ParameterTable<models::TraceStdp::Parameters> {
  using P = models::TraceStdp::Parameters;
  static constexpr std::array<Field<P>, 8> fields{{
      {"tau_pre_ms", &P::tau_pre_ms},
      {"tau_post1_ms", &P::tau_post1_ms},
      {"tau_post2_ms", &P::tau_post2_ms},
      {"nu_pre", &P::nu_pre},
      {"nu_post", &P::nu_post},
      {"w_min", &P::w_min},
      {"w_max", &P::w_max},
      {"pre_sign", &P::pre_sign},
  }};
};

std::string_view to_name(models::Integration value);
std::string_view to_name(models::PreTermSign value);
// The enumerations by name ("euler", "exponential"; "potentiate", "depress") or as the bound
// enum values; `owner` and `field` name the parameter in errors.
models::Integration integration_from(py::handle value, std::string_view owner, std::string_view field);
models::PreTermSign pre_sign_from(py::handle value, std::string_view owner, std::string_view field);
double number_from(py::handle value, std::string_view owner, std::string_view field);

template <class P>
std::string parameter_names() {
  std::string names;
  for (const auto& f : ParameterTable<P>::fields) names += (names.empty() ? "" : ", ") + std::string(f.name);
  return names;
}

// Sets the fields of `p` named by the keys of `values`; `owner` (a model's or rule's name) names
// the struct in errors.
template <class P>
void apply(P& p, const py::dict& values, std::string_view owner) {
  for (const auto& [key, value] : values) {
    const std::string name = py::str(key);
    const Field<P>* field = nullptr;
    for (const auto& f : ParameterTable<P>::fields)
      if (name == f.name) field = &f;
    if (!field) fail_parameter("{} has no parameter '{}'; expected one of: {}", owner, name, parameter_names<P>());
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(p.*member)>;
          if constexpr (std::is_same_v<T, double>)
            p.*member = number_from(value, owner, name);
          else if constexpr (std::is_same_v<T, models::Integration>)
            p.*member = integration_from(value, owner, name);
          else
            p.*member = pre_sign_from(value, owner, name);
        },
        field->member);
  }
}

template <class P>
P parameters_from(const py::dict& values, std::string_view owner, P p = {}) {
  apply(p, values, owner);
  return p;
}

// The fields of `p` as a dict (enumerations by name).
template <class P>
py::dict as_dict(const P& p) {
  py::dict d;
  for (const auto& f : ParameterTable<P>::fields)
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(p.*member)>;
          if constexpr (std::is_same_v<T, double>)
            d[f.name] = p.*member;
          else
            d[f.name] = std::string(to_name(p.*member));
        },
        f.member);
  return d;
}

}  // namespace neuroshard::python
