# A project that asks the installed package for the models component only, the way a user who
# declares networks in C++ would: it needs Eigen (and what the engine needs) and nothing of
# OpenCV, toml++, spdlog or MPI, which the test disables while this project is configured.
cmake_minimum_required(VERSION 3.25)
project(neuroshard_models_consumer LANGUAGES CXX)

find_package(neuroshard REQUIRED COMPONENTS models)

# Only what was asked for, and what it links, is imported.
foreach(component ensemble hw)
  if(TARGET neuroshard::${component})
    message(FATAL_ERROR "find_package(neuroshard COMPONENTS models) also imported neuroshard::${component}")
  endif()
endforeach()
if(NOT TARGET neuroshard::core)
  message(FATAL_ERROR "find_package(neuroshard COMPONENTS models) did not import neuroshard::core, which models links")
endif()

add_executable(expert_presentations expert_presentations.cpp)
target_link_libraries(expert_presentations PRIVATE neuroshard::models)
