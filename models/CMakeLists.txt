# The shipped neuron models and trace STDP are compiled here (their headers declare the phase
# functions, and the plastic projection's instantiation extern), so that a program using them runs
# this build's code whatever its own compiler flags; docs/models.md says what stays in headers.
neuroshard_library(models
  SOURCES src/connectivity.cpp src/expected_drive.cpp src/weight_normalisation.cpp
          src/lif_cond.cpp src/lif_cond_adaptive.cpp src/lif_curr.cpp src/nir_neurons.cpp src/poisson_source.cpp
          src/presentations.cpp src/spike_list_source.cpp src/trace_stdp.cpp src/weight_matrix.cpp
  PUBLIC_DEPENDS neuroshard::core Eigen3::Eigen)
# NIR's reference arithmetic, operation for operation: no fused multiply-adds (src/nir_neurons.cpp).
set_source_files_properties(src/nir_neurons.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
