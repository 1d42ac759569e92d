# A separate project that uses an installed neuroshard the way any other project would.
cmake_minimum_required(VERSION 3.25)
project(neuroshard_consumer LANGUAGES CXX)

find_package(neuroshard REQUIRED)

# The package must be the one just installed, not a build tree or another installation.
if(NEUROSHARD_EXPECTED_PREFIX)
  cmake_path(IS_PREFIX NEUROSHARD_EXPECTED_PREFIX "${neuroshard_DIR}" NORMALIZE from_expected_prefix)
  if(NOT from_expected_prefix)
    message(FATAL_ERROR "neuroshard was found in ${neuroshard_DIR}, expected under ${NEUROSHARD_EXPECTED_PREFIX}")
  endif()
endif()
# The instruction set of the machine that built neuroshard is not imposed on its users.
get_target_property(flag_options neuroshard::flags INTERFACE_COMPILE_OPTIONS)
if(flag_options MATCHES "march=native")
  message(FATAL_ERROR "neuroshard::flags passes -march=native to consumers: ${flag_options}")
endif()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE neuroshard::core neuroshard::models neuroshard::ensemble)
