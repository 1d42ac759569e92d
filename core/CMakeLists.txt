neuroshard_library(core
  SOURCES src/synapse_matrix.cpp src/matrix_projection.cpp src/partition.cpp src/network_spec.cpp src/monitor.cpp
          src/simulator.cpp
          src/data_directory.cpp
  PUBLIC_DEPENDS fmt::fmt Threads::Threads Boost::headers)
# Where data_directory() looks: relative to the program's prefix first, then the configured prefix.
target_compile_definitions(neuroshard_core PRIVATE NEUROSHARD_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}"
                                                   NEUROSHARD_INSTALL_FULL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
