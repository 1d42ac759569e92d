# Every source file in src/ belongs to the library (one responsibility per file).
file(GLOB ENSEMBLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT ENSEMBLE_SOURCES)
  return()  # nothing to build yet
endif()
neuroshard_library(ensemble
  SOURCES ${ENSEMBLE_SOURCES}
  PUBLIC_DEPENDS neuroshard::models nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs spdlog::spdlog tomlplusplus::tomlplusplus Boost::boost)
# Pre-processing reproduces numpy's float64 arithmetic bit for bit: no fused multiply-add there.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/preprocess.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
target_compile_definitions(neuroshard_ensemble PRIVATE NEUROSHARD_VERSION="${PROJECT_VERSION}")
