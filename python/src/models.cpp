// The model classes (PoissonSource, LifCondAdaptive, LifCond, LifCurr, SpikeListSource) and their
// populations. A model class carries its name, input ports, monitorable variables and default
// parameters; a population exposes its state arrays as numpy views of the simulation's own
// storage, so reading them costs nothing and writing them changes the network.
#include "models.hpp"

#include <pybind11/stl.h>

#include <functional>
#include <map>

#include "neuroshard/models/all.hpp"
#include "parameters.hpp"

namespace neuroshard::python {

using namespace neuroshard::models;

std::string_view to_name(Integration value) { return value == Integration::Euler ? "euler" : "exponential"; }
std::string_view to_name(PreTermSign value) { return value == PreTermSign::Potentiate ? "potentiate" : "depress"; }

double number_from(py::handle value, std::string_view owner, std::string_view field) {
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value) || py::hasattr(value, "__float__")))
    fail_parameter("{}: parameter {} must be a number, got {} ({})", owner, field,
                   std::string(py::str(py::repr(value))), std::string(py::str(value.get_type().attr("__name__"))));
  return value.cast<double>();
}

models::Integration integration_from(py::handle value, std::string_view owner, std::string_view field) {
  if (py::isinstance<Integration>(value)) return value.cast<Integration>();
  if (py::isinstance<py::str>(value)) {
    const std::string name = value.cast<std::string>();
    if (name == "euler") return Integration::Euler;
    if (name == "exponential") return Integration::Exponential;
  }
  fail_parameter("{}: parameter {} must be 'euler' or 'exponential', got {}", owner, field,
                 std::string(py::str(py::repr(value))));
}

models::PreTermSign pre_sign_from(py::handle value, std::string_view owner, std::string_view field) {
  if (py::isinstance<PreTermSign>(value)) return value.cast<PreTermSign>();
  if (py::isinstance<py::str>(value)) {
    const std::string name = value.cast<std::string>();
    if (name == "potentiate") return PreTermSign::Potentiate;
    if (name == "depress") return PreTermSign::Depress;
  }
  fail_parameter("{}: parameter {} must be 'potentiate' or 'depress', got {}", owner, field,
                 std::string(py::str(py::repr(value))));
}

namespace {

template <class Names>
py::tuple names_of(const Names& names) {
  py::list list;
  for (auto n : names) list.append(std::string(n));
  return py::tuple(list);
}

using Adder = std::function<PopulationBase&(Partition&, std::string, std::size_t, const py::dict&)>;

// Model class (by its Python type object) -> how to add a population of it.
std::map<PyObject*, Adder>& adders() {
  static std::map<PyObject*, Adder> table;
  return table;
}

// The class that stands for model M: its constants as class attributes, not instantiable.
template <NeuronModel M>
py::class_<M> model_class(py::module_& m, const char* python_name, const char* doc) {
  py::class_<M> cls(m, python_name, doc);
  cls.attr("name") = std::string(M::name);
  cls.attr("ports") = names_of(M::ports);
  cls.attr("variables") = names_of(M::variables);
  return cls;
}

// The base of each population class, with what every model has.
template <NeuronModel M>
py::class_<Population<M>, PopulationBase> population_class(py::module_& m, const char* python_name) {
  py::class_<Population<M>, PopulationBase> cls(m, python_name);
  cls.def_property_readonly_static("variables", [](py::object) { return names_of(M::variables); });
  cls.def_property_readonly_static("ports", [](py::object) { return names_of(M::ports); });
  return cls;
}

template <class T>
std::span<T> span_of(AlignedVector<T>& values) {
  return {values.data(), values.size()};
}

// A state array of a population as a writeable view, the population wrapper its owner.
template <NeuronModel M, class T>
auto state_view(AlignedVector<T> M::State::*member) {
  return [member](py::object self) {
    auto& population = self.cast<Population<M>&>();
    return view(span_of(population.state().*member), self);
  };
}

void bind_conductance_adaptive(py::module_& m) {
  using M = LifCondAdaptive;
  model_class<M>(m, "LifCondAdaptive",
                 "Conductance-based LIF with the adaptive threshold theta (the reference's excitatory neurons)")
      .attr("parameters") = as_dict(M::Parameters{});
  population_class<M>(m, "LifCondAdaptivePopulation")
      .def_property_readonly("v", state_view<M>(&M::State::v), "Membrane potential (mV), a view")
      .def_property_readonly("ge", state_view<M>(&M::State::ge), "Excitatory conductance, a view")
      .def_property_readonly("gi", state_view<M>(&M::State::gi), "Inhibitory conductance, a view")
      .def_property_readonly("refractory_left", state_view<M>(&M::State::refractory_left),
                             "Refractory steps left, a view")
      .def_property_readonly("since_spike", state_view<M>(&M::State::since_spike), "Steps since the last spike, a view")
      .def_property(
          "theta",
          [](const Population<M>& p) {
            // Stored as theta_scaled x one gain common to the population (the decay of every
            // neuron's theta is one multiplication): theta itself is computed, so a copy.
            py::array_t<float> theta(p.size());
            for (Index i = 0; i < p.size(); ++i) theta.mutable_at(i) = static_cast<float>(p.state().theta(i));
            return theta;
          },
          [](Population<M>& p, const py::array_t<double, py::array::c_style | py::array::forcecast>& theta) {
            if (theta.ndim() != 1 || static_cast<std::size_t>(theta.size()) != p.size())
              fail_parameter("population '{}': theta has {} values, expected {} (one per neuron)", p.name(),
                             theta.size(), p.size());
            for (Index i = 0; i < p.size(); ++i) p.state().set_theta(i, theta.at(i));
          },
          "Adaptive threshold offset theta (mV) per neuron: reading gives a copy, assigning sets every neuron's");
  adders()[py::type::of<M>().ptr()] = [](Partition& partition, std::string name, std::size_t size,
                                         const py::dict& parameters) -> PopulationBase& {
    return partition.add_population<M>(std::move(name), size, parameters_from<M::Parameters>(parameters, M::name));
  };
}

void bind_conductance(py::module_& m) {
  using M = LifCond;
  model_class<M>(m, "LifCond", "Conductance-based LIF (the reference's inhibitory neurons)").attr("parameters") =
      as_dict(M::Parameters{});
  population_class<M>(m, "LifCondPopulation")
      .def_property_readonly("v", state_view<M>(&M::State::v), "Membrane potential (mV), a view")
      .def_property_readonly("ge", state_view<M>(&M::State::ge), "Excitatory conductance, a view")
      .def_property_readonly("gi", state_view<M>(&M::State::gi), "Inhibitory conductance, a view")
      .def_property_readonly("refractory_left", state_view<M>(&M::State::refractory_left),
                             "Refractory steps left, a view");
  adders()[py::type::of<M>().ptr()] = [](Partition& partition, std::string name, std::size_t size,
                                         const py::dict& parameters) -> PopulationBase& {
    return partition.add_population<M>(std::move(name), size, parameters_from<M::Parameters>(parameters, M::name));
  };
}

void bind_current(py::module_& m) {
  using M = LifCurr;
  model_class<M>(m, "LifCurr", "Current-based LIF").attr("parameters") = as_dict(M::Parameters{});
  population_class<M>(m, "LifCurrPopulation")
      .def_property_readonly("v", state_view<M>(&M::State::v), "Membrane potential (mV), a view")
      .def_property_readonly("i_syn", state_view<M>(&M::State::i_syn), "Synaptic current (nA), a view")
      .def_property_readonly("refractory_left", state_view<M>(&M::State::refractory_left),
                             "Refractory steps left, a view");
  adders()[py::type::of<M>().ptr()] = [](Partition& partition, std::string name, std::size_t size,
                                         const py::dict& parameters) -> PopulationBase& {
    return partition.add_population<M>(std::move(name), size, parameters_from<M::Parameters>(parameters, M::name));
  };
}

void bind_poisson(py::module_& m) {
  using M = PoissonSource;
  model_class<M>(m, "PoissonSource", "Poisson spike sources with piecewise-constant rates").attr("parameters") =
      as_dict(M::Parameters{});
  population_class<M>(m, "PoissonSourcePopulation")
      .def(
          "set_rates",
          [](Population<M>& p, const py::array_t<float, py::array::c_style | py::array::forcecast>& rates) {
            if (static_cast<std::size_t>(rates.size()) != p.size())
              fail_parameter("population '{}': rates has {} values, expected {} (one per source)", p.name(),
                             rates.size(), p.size());
            p.state().set_rates({rates.data(), static_cast<std::size_t>(rates.size())});
          },
          py::arg("rates"), "Sets every source's rate (Hz); any array of one value per source")
      .def(
          "set_all", [](Population<M>& p, float rate) { p.state().set_all(rate); }, py::arg("rate"),
          "Sets every source's rate (Hz) to one value")
      .def_property_readonly(
          "rates", [](const Population<M>& p) { return copy<float>(p.state().rate_hz); },
          "The sources' rates (Hz), a copy (set them with set_rates, which redraws the spike times)");
  adders()[py::type::of<M>().ptr()] = [](Partition& partition, std::string name, std::size_t size,
                                         const py::dict& parameters) -> PopulationBase& {
    return partition.add_population<M>(std::move(name), size, parameters_from<M::Parameters>(parameters, M::name));
  };
}

void bind_spike_list(py::module_& m) {
  using M = SpikeListSource;
  model_class<M>(m, "SpikeListSource", "Sources that fire at given times (times rounded to the nearest step)")
      .attr("parameters") = py::dict(py::arg("times_ms") = py::list(), py::arg("sources") = py::list());
  population_class<M>(m, "SpikeListSourcePopulation");
  adders()[py::type::of<M>().ptr()] = [](Partition& partition, std::string name, std::size_t size,
                                         const py::dict& parameters) -> PopulationBase& {
    M::Parameters p;
    py::array_t<double, py::array::c_style | py::array::forcecast> times;
    py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> sources;
    for (const auto& [key, value] : parameters) {
      const std::string field = py::str(key);
      if (field == "times_ms")
        times = value.cast<decltype(times)>();
      else if (field == "sources")
        sources = value.cast<decltype(sources)>();
      else
        fail_parameter("{} has no parameter '{}'; expected one of: times_ms, sources", M::name, field);
    }
    const auto n = times ? times.size() : 0, n_sources = sources ? sources.size() : 0;
    if (n != n_sources)
      fail_parameter("{}: times_ms has {} values and sources {}; give one source per spike time", M::name, n,
                     n_sources);
    for (py::ssize_t k = 0; k < n; ++k) {
      const std::int64_t source = sources.at(k);
      if (source < 0 || static_cast<std::size_t>(source) >= size)
        fail_parameter("{}: sources[{}] = {} out of range, expected 0 .. {}", M::name, k, source, size - 1);
      p.spikes.push_back({times.at(k), static_cast<Index>(source)});
    }
    return partition.add_population<M>(std::move(name), size, p);
  };
}

}  // namespace

PopulationBase& add_population(Partition& partition, py::handle model, std::string name, std::size_t size,
                               const py::dict& parameters) {
  const auto it = adders().find(model.ptr());
  if (it == adders().end())
    fail_parameter(
        "add_population: model must be one of PoissonSource, LifCondAdaptive, LifCond, LifCurr, "
        "SpikeListSource, got {}",
        std::string(py::str(py::repr(model))));
  return it->second(partition, std::move(name), size, parameters);
}

void bind_models(py::module_& m) {
  py::enum_<Integration>(m, "Integration", "How a linear decay is advanced by one step")
      .value("Euler", Integration::Euler)
      .value("Exponential", Integration::Exponential);
  py::enum_<PreTermSign>(m, "PreTermSign", "Sign of the pre-synaptic term of trace STDP")
      .value("Potentiate", PreTermSign::Potentiate)
      .value("Depress", PreTermSign::Depress);

  py::class_<PopulationBase>(m, "Population", "A group of neurons of one model, owned by its partition")
      .def_property_readonly("name", &PopulationBase::name)
      .def_property_readonly("size", &PopulationBase::size)
      .def("__len__", &PopulationBase::size)
      .def_property_readonly("model_name", [](const PopulationBase& p) { return std::string(p.model_name()); })
      .def_property_readonly(
          "spikes", [](const PopulationBase& p) { return copy<Index>(p.spikes()); },
          "The neurons that fired at the last step, a copy")
      .def(
          "read",
          [](const PopulationBase& p, std::string_view variable, Index neuron) {
            if (neuron >= p.size())
              fail_parameter("population '{}': neuron {} out of range, expected < {}", p.name(), neuron, p.size());
            return p.read(p.variable_index(variable), neuron);
          },
          py::arg("variable"), py::arg("neuron"), "The value of one monitorable variable of one neuron")
      .def("__repr__", [](const PopulationBase& p) {
        return fmt::format("<neuroshard.Population '{}': {} x {}>", p.name(), p.size(), p.model_name());
      });

  bind_poisson(m);
  bind_conductance_adaptive(m);
  bind_conductance(m);
  bind_current(m);
  bind_spike_list(m);
}

}  // namespace neuroshard::python
