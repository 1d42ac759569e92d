# The tests of this folder, one program. NirExpert's set-up writes an exported expert and its run
# for the checks by NIR's own code below: one process for the suite.
set(NEUROSHARD_NIR_PEERS "${PROJECT_SOURCE_DIR}/../shared/peers/nir" CACHE PATH "Folder of NIR's reference code and sample files")
set(nir_work ${CMAKE_CURRENT_BINARY_DIR}/nir-work)
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
neuroshard_test(nir_tests SOURCES ${TESTS} LIBS neuroshard::nir neuroshard::ensemble PkgConfig::HDF5 WHOLE_SUITES NirExpert)
target_compile_definitions(nir_tests PRIVATE NEUROSHARD_NIR_PEERS="${NEUROSHARD_NIR_PEERS}" NEUROSHARD_NIR_WORK="${nir_work}")
set_tests_properties(NirExpert PROPERTIES FIXTURES_SETUP nir_expert_files)

# NIR's own reader and simulation on what neuroshard writes and runs (Debian's python3 with numpy
# and h5py, scripts/install-deps.sh): registered when they are there.
if(NOT TARGET neuroshard OR NOT EXISTS ${NEUROSHARD_NIR_PEERS}/simulate_nir.py)
  return()
endif()
execute_process(COMMAND /usr/bin/python3 -c "import numpy, h5py" RESULT_VARIABLE nir_python OUTPUT_QUIET ERROR_QUIET)
if(NOT nir_python EQUAL 0)
  message(STATUS "neuroshard: no /usr/bin/python3 with numpy and h5py: the NIR peer checks are not registered")
  return()
endif()
set(check /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nir_peer_check.py ${NEUROSHARD_NIR_PEERS})
set(fixtures ${NEUROSHARD_FIXTURES}/nir)
add_test(NAME nir_peer.reference COMMAND ${check} compare $<TARGET_FILE:neuroshard> ${NEUROSHARD_NIR_PEERS}/reference_graph.nir
                                         ${NEUROSHARD_NIR_PEERS}/reference_input.json ${nir_work})
foreach(sample lif_norse lif_rockpool two_lif_neurons braille_noDelay_bias_zero braille_noDelay_noBias_subtract)
  set(options "")
  if(sample STREQUAL "lif_rockpool")
    set(options --no-type-check)  # its Output's shape [1, 1, 1] is not its LIF's [1]
  endif()
  add_test(NAME nir_peer.sample.${sample}
           COMMAND ${check} compare $<TARGET_FILE:neuroshard> ${NEUROSHARD_NIR_PEERS}/samples/${sample}.nir
                   ${fixtures}/${sample}.input.json ${nir_work} ${options})
endforeach()
add_test(NAME nir_peer.export_check COMMAND ${check} export-check $<TARGET_FILE:neuroshard>
                                            ${NEUROSHARD_NIR_PEERS}/reference_graph.nir ${nir_work})
add_test(NAME nir_peer.expert_check COMMAND /usr/bin/python3 ${NEUROSHARD_NIR_PEERS}/check_nir.py ${nir_work}/expert.nir)
add_test(NAME nir_peer.expert_run COMMAND ${check} compare-run ${nir_work}/expert.nir ${nir_work}/expert-input.json
                                          ${nir_work}/expert-run.json)
set_tests_properties(nir_peer.expert_check nir_peer.expert_run PROPERTIES FIXTURES_REQUIRED nir_expert_files)
