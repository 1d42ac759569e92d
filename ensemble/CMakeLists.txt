# Every source file in src/ belongs to the library (one responsibility per file).
file(GLOB ENSEMBLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT ENSEMBLE_SOURCES)
  return()  # nothing to build yet
endif()
# Runs spread over processes (mpirun, srun) when MPI is found; OFF builds the single-process
# program, which refuses to be started as several processes.
# Only the MPI C API is called (from C++): no C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(NEUROSHARD_MPI "Spread the experts of a run over MPI processes" ${MPI_CXX_FOUND})
if(NEUROSHARD_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "NEUROSHARD_MPI is ON but no MPI was found (install libopenmpi-dev, or -DNEUROSHARD_MPI=OFF)")
endif()
# Exactly one implementation of the world communicator is built (src/world/).
if(NEUROSHARD_MPI)
  list(APPEND ENSEMBLE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/world/mpi_world.cpp)
  set(ENSEMBLE_MPI MPI::MPI_CXX)
else()
  list(APPEND ENSEMBLE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/world/serial_world.cpp)
endif()
message(STATUS "neuroshard: MPI ${NEUROSHARD_MPI}")
neuroshard_library(ensemble
  SOURCES ${ENSEMBLE_SOURCES}
  PUBLIC_DEPENDS neuroshard::models nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs spdlog::spdlog tomlplusplus::tomlplusplus Boost::boost
                  ${ENSEMBLE_MPI}
                  # .npy files (npy_file.cpp): header-only and compiled in, so not asked of the package's users
                  $<BUILD_INTERFACE:xtensor>)
# Pre-processing reproduces numpy's float64 arithmetic bit for bit: no fused multiply-add there.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/preprocess.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
target_compile_definitions(neuroshard_ensemble PRIVATE NEUROSHARD_VERSION="${PROJECT_VERSION}")
