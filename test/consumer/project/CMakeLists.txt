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

# Every installed header compiles cleanly in a user's strict build: one source includes them all,
# compiled with the warnings most projects turn on, as errors. The package's include folder is
# taken as an ordinary one here (imported targets' are system folders, whose warnings compilers
# hide); its dependencies' stay system folders.
set_target_properties(neuroshard::core neuroshard::models neuroshard::ensemble neuroshard::hw neuroshard::nir PROPERTIES SYSTEM FALSE)
get_target_property(include_dirs neuroshard::core INTERFACE_INCLUDE_DIRECTORIES)
set(includes "")
foreach(dir IN LISTS include_dirs)
  file(GLOB_RECURSE headers RELATIVE ${dir} ${dir}/neuroshard/*.hpp)
  foreach(header IN LISTS headers)
    string(APPEND includes "#include <${header}>\n")
  endforeach()
endforeach()
if(includes STREQUAL "")
  message(FATAL_ERROR "no neuroshard headers found under ${include_dirs}")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${includes}int main() {}\n")
add_executable(all_headers ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
target_link_libraries(all_headers PRIVATE neuroshard::core neuroshard::models neuroshard::ensemble neuroshard::hw neuroshard::nir)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(all_headers PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
