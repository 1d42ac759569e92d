find_package(GTest REQUIRED)
include(GoogleTest)
# Tests read real data from ../shared/data relative to the project root.
set(NEUROSHARD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real data")
set(NEUROSHARD_FIXTURES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# One test program per folder, compiled a few files at a time as one translation unit (the
# headers of GoogleTest, Eigen and the libraries are parsed once per batch, not once per file).
# WHOLE_SUITES: suites registered as one ctest test each instead of one per test, for suites whose
# set-up is a whole run that every test process would otherwise repeat.
function(neuroshard_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;WHOLE_SUITES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}"
                                             NEUROSHARD_FIXTURES="${NEUROSHARD_FIXTURES}")
  if(ARG_WHOLE_SUITES)
    list(JOIN ARG_WHOLE_SUITES ".*:" whole)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${whole}.*")
    foreach(suite ${ARG_WHOLE_SUITES})
      add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
      set_tests_properties(${suite} PROPERTIES FAIL_REGULAR_EXPRESSION "\\[  PASSED  \\] 0 tests")  # a renamed suite
    endforeach()
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

foreach(dir core models ensemble hw nir tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The installed package, used by a separate project.
add_subdirectory(consumer)
