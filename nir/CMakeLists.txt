# NIR (Neuromorphic Intermediate Representation) graph files: read, run as a network, written
# from a network or a trained expert. HDF5 through Debian's libhdf5-dev (its C API).
neuroshard_library(nir
  SOURCES src/graph.cpp src/hdf5_reader.cpp src/hdf5_writer.cpp src/evaluation_order.cpp src/lowering.cpp
          src/graded_projection.cpp src/run.cpp src/export.cpp
          src/expert_export.cpp
  PUBLIC_DEPENDS neuroshard::models neuroshard::hw nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS PkgConfig::HDF5)
