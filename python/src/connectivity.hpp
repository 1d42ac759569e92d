#pragma once
// Partition.connect: the connectivity description and the plasticity rule arrive as Python
// objects (Dense, Sparse, OneToOne, AllToAllButSelf; None, StaticWeights or TraceStdp).
#include <string_view>

#include "bindings.hpp"
#include "neuroshard/core/partition.hpp"

namespace neuroshard::python {

ProjectionBase& connect(Partition& partition, PopulationBase& source, PopulationBase& target, std::string_view port,
                        py::handle spec, py::handle rule);

}  // namespace neuroshard::python
