# Fuzz targets for the loaders of untrusted input (model files, configurations, image lists),
# built with clang's libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer. A project of its
# own, which builds the libraries from the source tree above with the same instrumentation:
#   cmake -S test/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && ninja -C build-fuzz
# test/fuzz/run.sh does that and runs each target for a bounded time on its corpus.
cmake_minimum_required(VERSION 3.20)
project(neuroshard_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Instrument everything built below for coverage and memory errors; only the targets link the
# fuzzer's main.
set(NEUROSHARD_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-fsanitize=fuzzer-no-link ${NEUROSHARD_FUZZ_FLAGS})
add_link_options(${NEUROSHARD_FUZZ_FLAGS})

set(NEUROSHARD_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(NEUROSHARD_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(NEUROSHARD_BUILD_EXAMPLES OFF CACHE BOOL "" FORCE)
set(NEUROSHARD_NATIVE OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. neuroshard EXCLUDE_FROM_ALL)

foreach(target fuzz_model_file fuzz_protocol_config fuzz_image_list)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE neuroshard::ensemble)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
