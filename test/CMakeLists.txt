find_package(GTest REQUIRED)
include(GoogleTest)
# Tests read real data from ../shared/data relative to the project root.
set(NEUROSHARD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real data")
set(NEUROSHARD_FIXTURES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# One test program per folder, compiled a few files at a time as one translation unit (the
# headers of GoogleTest, Eigen and the libraries are parsed once per batch, not once per file).
function(neuroshard_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}"
                                             NEUROSHARD_FIXTURES="${NEUROSHARD_FIXTURES}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir core models ensemble hw tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The installed package, used by a separate project.
add_subdirectory(consumer)
