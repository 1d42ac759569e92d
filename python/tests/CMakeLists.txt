# The Python module's tests: pytest, one ctest test per file, under the label "python". They
# import the package from the build tree and compare with C++ programs of the same networks.
add_executable(python_spike_reference spike_reference.cpp)
target_link_libraries(python_spike_reference PRIVATE neuroshard::models)

set(environment
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "NEUROSHARD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "NEUROSHARD_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "NEUROSHARD_SHARED_DATA=${NEUROSHARD_SHARED_DATA}"
    "NEUROSHARD_PYTHON_INSTALL_DIR=${NEUROSHARD_PYTHON_INSTALL_DIR}"
    "NEUROSHARD_CMAKE=${CMAKE_COMMAND}"
    "NEUROSHARD_SPIKE_REFERENCE=$<TARGET_FILE:python_spike_reference>")
if(TARGET reference_expert)
  list(APPEND environment "NEUROSHARD_REFERENCE_EXPERT=$<TARGET_FILE:reference_expert>")
endif()
if(TARGET python_presentation_speed)
  list(APPEND environment "NEUROSHARD_PRESENTATION_SPEED=$<TARGET_FILE:python_presentation_speed>")
endif()

file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q --tb=short -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT "${environment}" TIMEOUT 900)
endforeach()
# Installing the whole build tree into a fresh prefix takes the installed-package test's label too.
if(TEST python.test_install)
  set_tests_properties(python.test_install PROPERTIES LABELS "python;install")
endif()
