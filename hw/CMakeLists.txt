file(GLOB HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT HW_SOURCES)
  return()  # nothing to build yet
endif()
neuroshard_library(hw
  SOURCES ${HW_SOURCES}
  PUBLIC_DEPENDS neuroshard::models nlohmann_json::nlohmann_json)
# The built-in resource profiles are data files: read from the source tree while it exists, from
# the installed data directory otherwise.
install(DIRECTORY profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/neuroshard/profiles)
target_compile_definitions(neuroshard_hw PRIVATE
  NEUROSHARD_HW_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles"
  NEUROSHARD_HW_INSTALLED_PROFILE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/neuroshard/profiles")
