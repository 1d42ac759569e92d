# cmake -DBUILD_TREE=... -DCONSUMER_SOURCE=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#       -DNATIVE_PROGRAM=... [-DSLOWDOWN_LIMIT=1.3] [-DROUNDS=3] -P models_consumer.cmake
# Installs BUILD_TREE into WORK_DIR/prefix and builds CONSUMER_SOURCE (models_project/) against
# it, asking for the models component only, with plain -O2 and with OpenCV, toml++, spdlog, MPI and
# nlohmann_json made unfindable: the package config must not look for them. Then runs the consumer's
# expert_presentations and NATIVE_PROGRAM (the same source built inside neuroshard, with its own
# flags) in turn, ROUNDS times each: their fingerprints of every spike and weight must be equal,
# and with SLOWDOWN_LIMIT the consumer's fastest training presentation (CPU time) must be within
# that factor of the native one's. Prints both sides' figures.
foreach(var BUILD_TREE CONSUMER_SOURCE WORK_DIR GENERATOR CXX_COMPILER NATIVE_PROGRAM)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "models_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT ROUNDS)
  set(ROUNDS 3)
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${prefix} ${consumer_build})

# Runs a command, showing what it printed only if it fails.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}): ${ARGN}\n${output}")
  endif()
endfunction()

run_step("install" ${CMAKE_COMMAND} --install ${BUILD_TREE} --prefix ${prefix})
set(unfindable "")
foreach(package OpenCV tomlplusplus spdlog MPI nlohmann_json)
  list(APPEND unfindable -DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON)
endforeach()
run_step("configure the models-only consumer" ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${consumer_build} -G ${GENERATOR}
         -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2"
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${unfindable})
run_step("build the models-only consumer" ${CMAKE_COMMAND} --build ${consumer_build})

# One run: its output, and the variables <side>_fingerprint and <side>_train_cpu / _test_cpu
# (the fastest so far) in the caller's scope.
macro(run_side side program)
  execute_process(COMMAND ${program} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${program} failed (${result}):\n${output}${errors}")
  endif()
  string(REGEX MATCH "fingerprint [^\n]*" fingerprint "${output}")
  string(REGEX MATCH "train_presentation_ms cpu ([0-9.]+)" _ "${output}")
  set(train ${CMAKE_MATCH_1})
  string(REGEX MATCH "test_presentation_ms cpu ([0-9.]+)" _ "${output}")
  set(test ${CMAKE_MATCH_1})
  if(fingerprint STREQUAL "" OR train STREQUAL "" OR test STREQUAL "")
    message(FATAL_ERROR "${program} printed no fingerprint or times:\n${output}")
  endif()
  if(DEFINED ${side}_fingerprint AND NOT fingerprint STREQUAL ${side}_fingerprint)
    message(FATAL_ERROR "${program} printed two fingerprints in two runs: ${${side}_fingerprint} / ${fingerprint}")
  endif()
  set(${side}_fingerprint "${fingerprint}")
  if(NOT DEFINED ${side}_train_cpu OR train LESS ${side}_train_cpu)
    set(${side}_train_cpu ${train})
  endif()
  if(NOT DEFINED ${side}_test_cpu OR test LESS ${side}_test_cpu)
    set(${side}_test_cpu ${test})
  endif()
  message(STATUS "${side}: ${fingerprint}; training ${train} ms, test ${test} ms a presentation (CPU)")
endmacro()

foreach(round RANGE 1 ${ROUNDS})
  run_side(native ${NATIVE_PROGRAM})
  run_side(consumer ${consumer_build}/expert_presentations)
endforeach()

message(STATUS "ms per presentation (CPU, fastest of ${ROUNDS}):  training  test")
message(STATUS "  neuroshard's own build                     ${native_train_cpu}  ${native_test_cpu}")
message(STATUS "  consumer, plain -O2, installed package     ${consumer_train_cpu}  ${consumer_test_cpu}")
if(NOT consumer_fingerprint STREQUAL native_fingerprint)
  message(FATAL_ERROR "the consumer built with plain -O2 computes other spikes or weights than neuroshard's own build:\n"
                      "  consumer: ${consumer_fingerprint}\n  native:   ${native_fingerprint}")
endif()
if(SLOWDOWN_LIMIT)
  # consumer <= limit x native, in hundredths of a millisecond and tenths of the limit (CMake's
  # math is integer; the times are printed with three decimals, the limit with one, as 1.3)
  foreach(side native consumer)
    string(REGEX REPLACE "^([0-9]+)\\.([0-9][0-9]).*$" "\\1\\2" ${side}_centi "${${side}_train_cpu}")
  endforeach()
  string(REGEX REPLACE "^([0-9]+)\\.([0-9])$" "\\1\\2" limit_tenths "${SLOWDOWN_LIMIT}")
  math(EXPR allowed "${native_centi} * ${limit_tenths} / 10")
  if(consumer_centi GREATER allowed)
    message(FATAL_ERROR "the consumer built with plain -O2 trains at ${consumer_train_cpu} ms a presentation, more than "
                        "${SLOWDOWN_LIMIT} x neuroshard's own ${native_train_cpu} ms")
  endif()
endif()
