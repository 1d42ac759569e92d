file(GLOB HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT HW_SOURCES)
  return()  # nothing to build yet
endif()
neuroshard_library(hw
  SOURCES ${HW_SOURCES}
  PUBLIC_DEPENDS neuroshard::models nlohmann_json::nlohmann_json)
# The built-in resource profiles (profiles/*.json) are data files, installed and found with the
# other data files (cmake/DataFiles.cmake): <data folder>/profiles.
