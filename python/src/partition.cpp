// Partition and monitors. The objects a partition creates (populations, projections, monitors)
// stay owned by it: each Python object that refers to one keeps its partition alive. Running
// releases the interpreter lock, so other Python threads go on while the network steps.
#include <pybind11/stl.h>

#include "connectivity.hpp"
#include "models.hpp"
#include "neuroshard/core/monitor.hpp"
#include "neuroshard/core/partition.hpp"

namespace neuroshard::python {

namespace {

PartitionConfig partition_config(double dt_ms, std::uint64_t seed, std::uint64_t key, double max_delay_ms,
                                 bool flush_subnormals) {
  return {.dt_ms = dt_ms, .seed = seed, .key = key, .max_delay_ms = max_delay_ms, .flush_subnormals = flush_subnormals};
}

void bind_monitors(py::module_& m) {
  py::class_<SpikeCountMonitor>(m, "SpikeCountMonitor", "Spike count per neuron since the last restart()")
      .def_property_readonly(
          "counts", [](py::object self) { return view(self.cast<const SpikeCountMonitor&>().counts(), self); },
          "The counts, a read-only view that follows the simulation")
      .def("total", &SpikeCountMonitor::total)
      .def("restart", &SpikeCountMonitor::restart, "Sets every count to zero (a new counting window)");

  py::class_<FirstSpikeMonitor>(m, "FirstSpikeMonitor",
                                "Each neuron's first spike since the last restart(from_step), in steps from from_step, "
                                "or NO_SPIKE (-1)")
      .def_property_readonly(
          "first_spikes",
          [](py::object self) { return view(self.cast<const FirstSpikeMonitor&>().first_spikes(), self); },
          "The steps, a read-only view that follows the simulation")
      .def("restart", &FirstSpikeMonitor::restart, py::arg("from_step"))
      .def_property_readonly_static("NO_SPIKE", [](py::object) { return FirstSpikeMonitor::kNoSpike; });

  py::class_<SpikeRasterMonitor>(m, "SpikeRasterMonitor", "Every spike of a population, in step order")
      .def(
          "events",
          [](const SpikeRasterMonitor& monitor) {
            const auto& events = monitor.events();
            py::array_t<Step> steps(events.size());
            py::array_t<Index> neurons(events.size());
            for (std::size_t k = 0; k < events.size(); ++k) {
              steps.mutable_at(k) = events[k].step;
              neurons.mutable_at(k) = events[k].neuron;
            }
            return py::make_tuple(steps, neurons);
          },
          "(steps, neurons): two new arrays, one entry per spike")
      .def("__len__", [](const SpikeRasterMonitor& monitor) { return monitor.events().size(); })
      .def("clear", &SpikeRasterMonitor::clear);

  py::class_<StateTraceMonitor>(m, "StateTraceMonitor", "One variable of chosen neurons at the end of every step")
      .def(
          "samples",
          [](const StateTraceMonitor& monitor) {
            const std::size_t steps = monitor.steps_recorded(), n = monitor.neurons().size();
            py::array_t<double> samples({steps, n});
            for (std::size_t s = 0; s < steps; ++s)
              for (std::size_t k = 0; k < n; ++k) samples.mutable_at(s, k) = monitor.at(s, k);
            return samples;
          },
          "steps x neurons, a new array")
      .def_property_readonly("neurons", [](const StateTraceMonitor& monitor) { return copy<Index>(monitor.neurons()); })
      .def_property_readonly("steps_recorded", &StateTraceMonitor::steps_recorded);
}

// Every object a partition owns is returned as a reference that keeps the partition alive.
constexpr auto kOwned = py::return_value_policy::reference_internal;

}  // namespace

void bind_partition(py::module_& m) {
  bind_monitors(m);

  py::class_<Partition>(m, "Partition",
                        "An isolated sub-network: populations, projections, spike queues, a random stream, monitors")
      .def(
          py::init([](double dt_ms, std::uint64_t seed, std::uint64_t key, double max_delay_ms, bool flush_subnormals) {
            return std::make_unique<Partition>(partition_config(dt_ms, seed, key, max_delay_ms, flush_subnormals));
          }),
          py::arg("dt_ms") = 0.1, py::arg("seed") = 0, py::kw_only(), py::arg("key") = 0,
          py::arg("max_delay_ms") = 25.0, py::arg("flush_subnormals") = false)
      .def_property_readonly("dt_ms", [](const Partition& p) { return p.config().dt_ms; })
      .def_property_readonly("seed", [](const Partition& p) { return p.config().seed; })
      .def_property_readonly("key", [](const Partition& p) { return p.config().key; })
      .def_property_readonly("max_delay_ms", [](const Partition& p) { return p.config().max_delay_ms; })
      .def_property_readonly("flush_subnormals", [](const Partition& p) { return p.config().flush_subnormals; })
      .def_property_readonly("now", &Partition::now, "The current step")
      .def_property_readonly("time_ms", [](const Partition& p) { return p.time().ms(p.now()); })
      .def_property_readonly("max_delay_steps", &Partition::max_delay_steps)
      .def(
          "add_population",
          [](Partition& p, py::handle model, std::string name, std::size_t size, const py::kwargs& parameters)
              -> PopulationBase& { return add_population(p, model, std::move(name), size, parameters); },
          py::arg("model"), py::arg("name"), py::arg("size"), kOwned,
          "Adds `size` neurons of `model` (PoissonSource, LifCondAdaptive, LifCond, LifCurr, SpikeListSource), the "
          "model's parameters as keywords")
      .def(
          "connect",
          [](Partition& p, PopulationBase& source, PopulationBase& target, std::string_view port, py::handle spec,
             py::handle rule) -> ProjectionBase& { return connect(p, source, target, port, spec, rule); },
          py::arg("source"), py::arg("target"), py::arg("port"), py::arg("spec"), py::arg("rule") = py::none(), kOwned,
          "Connects source to target's input `port` as `spec` describes, with an optional plasticity rule")
      .def("monitor_spike_counts", &Partition::monitor_spike_counts, py::arg("population"), kOwned)
      .def("monitor_first_spikes", &Partition::monitor_first_spikes, py::arg("population"), kOwned)
      .def("monitor_spikes", &Partition::monitor_spikes, py::arg("population"), kOwned)
      .def("monitor_state", &Partition::monitor_state, py::arg("population"), py::arg("variable"), py::arg("neurons"),
           kOwned)
      .def("set_learning", &Partition::set_learning, py::arg("on"))
      .def_property_readonly("learning", &Partition::learning)
      .def("step", &Partition::step, py::call_guard<py::gil_scoped_release>())
      .def("run_steps", &Partition::run_steps, py::arg("steps"), py::call_guard<py::gil_scoped_release>())
      .def("run", &Partition::run, py::arg("duration_ms"), py::call_guard<py::gil_scoped_release>(),
           "Advances by duration_ms (rounded to whole steps)")
      .def("run_steps_relaxed", &Partition::run_steps_relaxed, py::arg("steps"),
           py::call_guard<py::gil_scoped_release>())
      .def("run_relaxed", &Partition::run_relaxed, py::arg("duration_ms"), py::call_guard<py::gil_scoped_release>(),
           "Like run, with quiet stretches advanced in closed form; returns the steps so advanced")
      .def("population", &Partition::population, py::arg("name"), kOwned)
      .def_property_readonly("populations",
                             [](py::object self) {
                               py::list list;
                               for (const auto& p : self.cast<const Partition&>().populations())
                                 list.append(py::cast(p.get(), kOwned, self));
                               return list;
                             })
      .def_property_readonly("projections",
                             [](py::object self) {
                               py::list list;
                               for (const auto& p : self.cast<const Partition&>().projections())
                                 list.append(py::cast(p.get(), kOwned, self));
                               return list;
                             })
      .def("synaptic_events", &Partition::synaptic_events)
      .def("__repr__", [](const Partition& p) {
        return fmt::format("<neuroshard.Partition dt_ms={} seed={} key={}: {} populations, {} projections, step {}>",
                           p.config().dt_ms, p.config().seed, p.config().key, p.populations().size(),
                           p.projections().size(), p.now());
      });
}

}  // namespace neuroshard::python
