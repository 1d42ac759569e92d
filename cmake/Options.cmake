# Compiler flags shared by every neuroshard target, collected on one interface target. It is
# exported (neuroshard::flags) with what users of the installed package need too: the C++
# standard of the headers, the sanitizer run-time of a sanitized build and Eigen's allocator
# setting. Warnings and -march=native stay with this project's own targets.
add_library(neuroshard_flags INTERFACE)
set_target_properties(neuroshard_flags PROPERTIES EXPORT_NAME flags)
target_compile_features(neuroshard_flags INTERFACE cxx_std_20)
target_compile_options(neuroshard_flags INTERFACE
  $<BUILD_INTERFACE:$<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unused-parameter>>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
  # GCC before 12.3 warns of its own AVX-512 intrinsics' deliberately undefined operands wherever
  # Eigen's kernels inline them (GCC bug 105593): on an AVX-512 machine, some 150 false
  # "may be used uninitialized" warnings would bury the real ones.
  target_compile_options(neuroshard_flags INTERFACE $<BUILD_INTERFACE:-Wno-maybe-uninitialized>)
endif()
if(NEUROSHARD_NATIVE)
  # The hot loops are written to auto-vectorise; the native instruction set decides how wide.
  # Not exported: an installed package must not impose the build machine's instructions on its users.
  target_compile_options(neuroshard_flags INTERFACE $<BUILD_INTERFACE:$<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>>)
endif()
# Eigen's allocator depends on the instruction set (AVX and AVX-512 raise its alignment and switch
# it from malloc to its own aligned blocks), and matrices cross the library boundary by value.
# One fixed alignment, the widest x86 vector, lets code built with and without -march=native
# allocate and free each other's matrices.
target_compile_definitions(neuroshard_flags INTERFACE EIGEN_MAX_ALIGN_BYTES=64)
if(NEUROSHARD_SANITIZE)
  target_compile_options(neuroshard_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(neuroshard_flags INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS neuroshard_flags EXPORT neuroshard_core_targets)  # every component links it
