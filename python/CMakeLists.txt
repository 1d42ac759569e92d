# The Python module: the engine, the models, the place-recognition pipeline and the hardware layer
# from Python, through pybind11. The build lays out the package in <build>/python/neuroshard
# (importable with PYTHONPATH=<build>/python); `cmake --install` puts it in
# <prefix>/${NEUROSHARD_PYTHON_INSTALL_DIR}. On by default when pybind11 is found, except under
# the sanitizers: an instrumented module only loads into an interpreter started with their run-time.

# Debian's interpreter, not one that comes first on PATH (pyenv, a virtual environment): numpy,
# OpenCV and pytest are installed as Debian packages for it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  # With Python3 found first, pybind11 builds for that interpreter (its FindPython mode).
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(neuroshard_python_default OFF)
if(pybind11_FOUND AND NOT NEUROSHARD_SANITIZE AND TARGET neuroshard_ensemble AND TARGET neuroshard_hw)
  set(neuroshard_python_default ON)
endif()
option(NEUROSHARD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev)" ${neuroshard_python_default})
message(STATUS "neuroshard: Python module ${NEUROSHARD_PYTHON}")
if(NOT NEUROSHARD_PYTHON)
  return()
endif()
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "NEUROSHARD_PYTHON is ON but pybind11 or the Python headers were not found for "
                      "${Python3_EXECUTABLE} (install pybind11-dev python3-dev, or -DNEUROSHARD_PYTHON=OFF)")
endif()

set(NEUROSHARD_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where under the install prefix the Python package goes")
set(package_dir ${PROJECT_BINARY_DIR}/python/neuroshard)

# Link-time optimisation would compile the bindings a second time at link, for no gain: the
# simulation's loops are the models' own, inlined as in any C++ program.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(neuroshard_python MODULE
  src/module.cpp src/errors.cpp src/json.cpp src/models.cpp src/connectivity.cpp src/partition.cpp
  src/interruptible.cpp src/ensemble.cpp src/hw.cpp)
target_compile_definitions(neuroshard_python PRIVATE NEUROSHARD_VERSION="${PROJECT_VERSION}")
target_link_libraries(neuroshard_python PRIVATE neuroshard::models neuroshard::ensemble neuroshard::hw)
set_target_properties(neuroshard_python PROPERTIES OUTPUT_NAME _neuroshard LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The package's Python files, copied beside the module whenever they change.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/neuroshard/*.py)
set(package_copies)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
                     DEPENDS ${source} VERBATIM)
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(neuroshard_python_package ALL DEPENDS ${package_copies})
add_dependencies(neuroshard_python neuroshard_python_package)

install(TARGETS neuroshard_python LIBRARY DESTINATION ${NEUROSHARD_PYTHON_INSTALL_DIR}/neuroshard COMPONENT python)
install(FILES ${package_sources} DESTINATION ${NEUROSHARD_PYTHON_INSTALL_DIR}/neuroshard COMPONENT python)

if(NEUROSHARD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(NEUROSHARD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
