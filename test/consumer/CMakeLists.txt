# The installed package works for another project (ctest label "install"): each test installs this
# build tree into a fresh prefix and uses it the way a user would.
set(consumer_arguments -DBUILD_TREE=${PROJECT_BINARY_DIR} -DGENERATOR=${CMAKE_GENERATOR}
                       -DCXX_COMPILER=${CMAKE_CXX_COMPILER})

# project/: every component with find_package(neuroshard), every installed header under strict
# warnings.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} ${consumer_arguments}
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)

# models_project/: find_package(neuroshard COMPONENTS models) without OpenCV, toml++, spdlog, MPI,
# built with plain -O2, runs the reference expert with the spikes and the speed of neuroshard's own
# build of the same program (expert_presentations_native, this build's flags). The speed is held
# to a bound in optimised builds only.
add_executable(expert_presentations_native models_project/expert_presentations.cpp)
target_link_libraries(expert_presentations_native PRIVATE neuroshard::models)
if(NEUROSHARD_SANITIZE)
  set(speed_arguments -DROUNDS=1)
else()
  set(speed_arguments -DROUNDS=3 -DSLOWDOWN_LIMIT=1.3)
endif()
add_test(NAME install_models_consumer
         COMMAND ${CMAKE_COMMAND} ${consumer_arguments} ${speed_arguments}
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/models_project
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/models
                 -DNATIVE_PROGRAM=$<TARGET_FILE:expert_presentations_native>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/models_consumer.cmake)
set_tests_properties(install_models_consumer PROPERTIES LABELS install TIMEOUT 600)

# The installed program stands alone: its data files under the prefix, no path into the source
# tree, and (in optimised builds: under the sanitizers it would take too long) the main job run
# from an empty folder.
if(TARGET neuroshard)
  if(NEUROSHARD_SANITIZE)
    set(run_main_job OFF)
  else()
    set(run_main_job ON)
  endif()
  add_test(NAME install_standalone_program
           COMMAND ${CMAKE_COMMAND} -DBUILD_TREE=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DOBJCOPY=${CMAKE_OBJCOPY} -DRUN_MAIN_JOB=${run_main_job} -DSANITIZED=${NEUROSHARD_SANITIZE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/standalone_program.cmake)
  set_tests_properties(install_standalone_program PROPERTIES LABELS install TIMEOUT 1200 PROCESSORS 2)
endif()
