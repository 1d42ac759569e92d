#pragma once
// The shipped neuron models: Partition.add_population(model, name, size, **parameters) looks the
// model class up here.
#include <string>

#include "bindings.hpp"
#include "neuroshard/core/partition.hpp"

namespace neuroshard::python {

// Adds a population of `model` (one of the bound model classes) to `partition`; the result refers
// into the partition (the caller keeps the partition alive for it).
PopulationBase& add_population(Partition& partition, py::handle model, std::string name, std::size_t size,
                               const py::dict& parameters);

}  // namespace neuroshard::python
