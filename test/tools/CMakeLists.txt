# Tests of the neuroshard program itself: they run the built binary, as a user would.
if(NOT TARGET neuroshard)
  return()
endif()
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM TESTS ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.cpp)
# HwCommand's set-up is one `hw compare` run: one process for the whole suite.
neuroshard_test(tools_tests SOURCES ${TESTS} LIBS neuroshard::ensemble WHOLE_SUITES HwCommand)
target_compile_definitions(tools_tests PRIVATE NEUROSHARD_PROGRAM="$<TARGET_FILE:neuroshard>")
add_dependencies(tools_tests neuroshard)
# Recognition accuracy on real data (ctest label "slow"): whole protocol runs, one test each, in
# optimised builds only (under the sanitizers a whole run takes too long).
if(NOT NEUROSHARD_SANITIZE)
add_executable(tools_accuracy_tests accuracy_bands.cpp)
target_link_libraries(tools_accuracy_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(tools_accuracy_tests PRIVATE NEUROSHARD_PROGRAM="$<TARGET_FILE:neuroshard>"
                           NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}" NEUROSHARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           NEUROSHARD_ACCURACY_WORK="${CMAKE_CURRENT_BINARY_DIR}/accuracy-work")
add_dependencies(tools_accuracy_tests neuroshard)
foreach(test CorridorFaithful CorridorRecommended NordlandMiniFaithful NordlandMiniRecommended NordlandThreeSeasonFaithful
             NordlandThreeSeasonRecommended)
  add_test(NAME accuracy.${test} COMMAND tools_accuracy_tests --gtest_filter=Accuracy.${test})
  set_tests_properties(accuracy.${test} PROPERTIES LABELS slow TIMEOUT 1200 PROCESSORS 2
                       FAIL_REGULAR_EXPRESSION "\\[  PASSED  \\] 0 tests")
endforeach()
endif()

# Runs of several processes started by the MPI launcher (ctest label "mpi"): one reference run
# of a single process, then runs of several processes compared with it.
if(NEUROSHARD_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(tools_test_mpi test_mpi.cpp)
  target_link_libraries(tools_test_mpi PRIVATE neuroshard::ensemble GTest::gtest_main)
  target_compile_definitions(tools_test_mpi PRIVATE NEUROSHARD_PROGRAM="$<TARGET_FILE:neuroshard>"
                             NEUROSHARD_SHARED_DATA="${NEUROSHARD_SHARED_DATA}"
                             NEUROSHARD_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                             NEUROSHARD_MPI_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/corridor-small.toml"
                             NEUROSHARD_MPI_WORK="${CMAKE_CURRENT_BINARY_DIR}/mpi-work")
  add_dependencies(tools_test_mpi neuroshard)
  foreach(test Reference TwoRanksGiveTheResultsOfOne ThreeRanksStageByStageGiveTheResultsOfOne EightRanksGiveTheResultsOfOne
               ExpertsOfTwoRanksResumeInOne ExpertsOfOneProcessResumeInTwoRanks AFailureOnOneRankEndsEveryRank)
    add_test(NAME tools_mpi.${test} COMMAND tools_test_mpi --gtest_filter=Mpi.${test})
    set_tests_properties(tools_mpi.${test} PROPERTIES LABELS mpi TIMEOUT 240 RESOURCE_LOCK neuroshard_mpi)
    if(test STREQUAL "Reference")
      set_tests_properties(tools_mpi.${test} PROPERTIES FIXTURES_SETUP neuroshard_mpi_reference)
    else()
      set_tests_properties(tools_mpi.${test} PROPERTIES FIXTURES_REQUIRED neuroshard_mpi_reference)
    endif()
  endforeach()
endif()

# The similarity and ground-truth .npy files as a place-recognition tool reads them: a Python
# check (numpy only) recomputes every entry's figures from them, after a run of the small
# corridor protocol. The Debian interpreter has numpy (scripts/install-deps.sh).
find_program(NEUROSHARD_PYTHON3 NAMES python3 HINTS /usr/bin)
if(NEUROSHARD_PYTHON3)
  set(similarity_work ${CMAKE_CURRENT_BINARY_DIR}/similarity-work)
  add_test(NAME similarity_files.self_test
           COMMAND ${NEUROSHARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_similarity.py --self-test)
  add_test(NAME similarity_files.run
           COMMAND neuroshard vpr run --config ${CMAKE_CURRENT_SOURCE_DIR}/corridor-small.toml
                   --data-root ${NEUROSHARD_SHARED_DATA} --out ${similarity_work} --threads 2 --no-progress)
  add_test(NAME similarity_files.check
           COMMAND ${NEUROSHARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_similarity.py ${similarity_work})
  set_tests_properties(similarity_files.run PROPERTIES FIXTURES_SETUP similarity_run TIMEOUT 600 PROCESSORS 2)
  set_tests_properties(similarity_files.check PROPERTIES FIXTURES_REQUIRED similarity_run)
  # `vpr run --vpr-bench` on the corridor data laid out as VPR-Bench does by the test itself: bad
  # ground truths refused by name before any training, and (label "slow") the whole run.
  set(vpr_bench_test ${NEUROSHARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/vpr_bench_corridor.py)
  add_test(NAME vpr_bench.errors COMMAND ${vpr_bench_test} errors $<TARGET_FILE:neuroshard>
                                         ${NEUROSHARD_SHARED_DATA}/corridor ${CMAKE_CURRENT_BINARY_DIR}/vpr-bench-errors)
  if(NOT NEUROSHARD_SANITIZE)
    add_test(NAME vpr_bench.corridor COMMAND ${vpr_bench_test} run $<TARGET_FILE:neuroshard>
                                             ${NEUROSHARD_SHARED_DATA}/corridor ${CMAKE_CURRENT_BINARY_DIR}/vpr-bench-run)
    set_tests_properties(vpr_bench.corridor PROPERTIES LABELS slow TIMEOUT 1200 PROCESSORS 2)
  endif()
endif()
