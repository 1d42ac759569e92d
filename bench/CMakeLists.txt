set(NEUROSHARD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real data")

add_executable(expert_presentation_bench expert_presentation_bench.cpp)
target_link_libraries(expert_presentation_bench PRIVATE neuroshard::ensemble benchmark::benchmark
                      opencv_imgcodecs opencv_imgproc)
target_compile_definitions(expert_presentation_bench PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}")

# What gathers and scatters cost against scalar indexed adds on this CPU.
add_executable(vector_memory_bench vector_memory_bench.cpp)
target_link_libraries(vector_memory_bench PRIVATE neuroshard::core benchmark::benchmark)

add_executable(expert_fingerprint expert_fingerprint.cpp)
target_link_libraries(expert_fingerprint PRIVATE neuroshard::ensemble opencv_imgcodecs opencv_imgproc)
target_compile_definitions(expert_fingerprint PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}")

add_executable(expert_presentation_profile expert_presentation_profile.cpp)
target_link_libraries(expert_presentation_profile PRIVATE neuroshard::ensemble opencv_imgcodecs opencv_imgproc)
target_compile_definitions(expert_presentation_profile PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}")

# End-to-end place-recognition benchmarks, and `bench-run`: every benchmark and the Brian2 peer
# on the same network and image, in one invocation, summarised in bench-results.json.
if(TARGET neuroshard_ensemble)
  add_executable(ensemble_bench ensemble_bench.cpp)
  target_link_libraries(ensemble_bench PRIVATE neuroshard::ensemble benchmark::benchmark)
  target_compile_definitions(ensemble_bench PRIVATE NEUROSHARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  add_custom_target(bench-run
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run --build-dir ${CMAKE_BINARY_DIR}
            --out ${CMAKE_BINARY_DIR}/bench-results.json
    DEPENDS ensemble_bench expert_presentation_bench
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL
    COMMENT "Benchmarks and the Brian2 peer side by side -> ${CMAKE_BINARY_DIR}/bench-results.json")
endif()

# The bit-accurate hardware emulator against the float engine on the same expert.
if(TARGET neuroshard_hw)
  add_executable(hw_emulator_bench hw_emulator_bench.cpp)
  target_link_libraries(hw_emulator_bench PRIVATE neuroshard::hw neuroshard::ensemble benchmark::benchmark opencv_imgcodecs opencv_imgproc)
  target_compile_definitions(hw_emulator_bench PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}")
endif()
