neuroshard_library(core
  SOURCES src/synapse_matrix.cpp src/partition.cpp src/monitor.cpp src/simulator.cpp
  PUBLIC_DEPENDS fmt::fmt Threads::Threads Boost::headers)
