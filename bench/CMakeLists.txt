set(NEUROSHARD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real data")

add_executable(expert_presentation_bench expert_presentation_bench.cpp)
target_link_libraries(expert_presentation_bench PRIVATE neuroshard::models benchmark::benchmark
                      opencv_imgcodecs opencv_imgproc)
target_compile_definitions(expert_presentation_bench PRIVATE NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}")
