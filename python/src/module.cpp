// The compiled part of the neuroshard Python package (neuroshard._neuroshard): the engine and the
// models at the top level, the place-recognition pipeline in `ensemble`, the hardware layer in
// `hw`. The package's __init__.py re-exports it.
#include "bindings.hpp"

PYBIND11_MODULE(_neuroshard, m) {
  using namespace neuroshard::python;
  m.doc() = "neuroshard: an event-driven spiking-network simulator (C++ engine, numpy interface)";
  m.attr("__version__") = NEUROSHARD_VERSION;
  bind_errors(m);
  bind_models(m);
  bind_connectivity(m);
  bind_partition(m);
  auto ensemble =
      m.def_submodule("ensemble", "Place recognition: protocol configurations, the pipeline, trained experts");
  bind_ensemble(ensemble);
  auto hw = m.def_submodule("hw", "The fixed-point hardware layer: chip profiles, compilation of experts");
  bind_hw(hw);
}
