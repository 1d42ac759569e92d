# cmake -DBUILD_TREE=... -DSOURCE_DIR=... [-DOBJCOPY=...] [-DRUN_MAIN_JOB=ON] [-DSANITIZED=ON]
#       -P standalone_program.cmake
# The installed neuroshard program stands alone. BUILD_TREE is installed into a fresh prefix in the
# system's temporary folder, outside SOURCE_DIR and BUILD_TREE; then
#   - the configurations, the embedded data and the hardware profiles must be under
#     <prefix>/share/neuroshard, as files, not links into the source tree;
#   - the installed program must hold no path into SOURCE_DIR (its build tree is inside it too),
#     debug information aside: it cannot open what it cannot name (a SANITIZED build's own reports
#     name the source files they point at: those names, and only those, are let through);
#   - with RUN_MAIN_JOB, the README's first command, `neuroshard vpr run` with no option, runs from an
#     empty folder to the end, reading the installed configurations and data (its log and its
#     results.json name them, and nothing under SOURCE_DIR), and `hw compile` of the experts it
#     trained finds the installed chip profiles.
foreach(var BUILD_TREE SOURCE_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "standalone_program.cmake: -D${var}=... is required")
  endif()
endforeach()

if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(temporary "$ENV{TMPDIR}")
else()
  set(temporary /tmp)
endif()
string(MD5 build_key "${BUILD_TREE}")
set(root "${temporary}/neuroshard-standalone-${build_key}")
foreach(tree SOURCE_DIR BUILD_TREE)
  cmake_path(IS_PREFIX ${tree} "${root}" NORMALIZE inside)
  if(inside)
    message(FATAL_ERROR "the temporary folder ${root} is inside ${tree} (${${tree}}): the test would not be honest")
  endif()
endforeach()
set(prefix "${root}/prefix")
set(empty "${root}/empty")
file(REMOVE_RECURSE "${root}")
file(MAKE_DIRECTORY "${empty}")

# Runs a command, showing what it printed only if it fails.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}): ${ARGN}\n${output}")
  endif()
endfunction()

run_step("install" ${CMAKE_COMMAND} --install "${BUILD_TREE}" --prefix "${prefix}")

# The data files, where the program looks for them.
set(data "${prefix}/share/neuroshard")
foreach(file configs/default.toml configs/recommended/nordland-mini.toml data/nordland-mini/frames.txt
             profiles/loihi1.json profiles/loihi2.json)
  if(NOT EXISTS "${data}/${file}" OR IS_SYMLINK "${data}/${file}")
    message(FATAL_ERROR "the installation has no file ${data}/${file}")
  endif()
endforeach()
file(GLOB_RECURSE links LIST_DIRECTORIES true "${data}/*")
foreach(path IN LISTS links)
  if(IS_SYMLINK "${path}")
    message(FATAL_ERROR "the installation holds a link, ${path}: a moved or deleted source tree would break it")
  endif()
endforeach()
file(GLOB summer "${data}/data/nordland-mini/summer/*.png")
list(LENGTH summer summer_images)
if(summer_images LESS 200)
  message(FATAL_ERROR "${data}/data/nordland-mini/summer holds ${summer_images} images, expected the 200 of the source")
endif()

# No path into the source tree in the program (debug information, which names the sources it was
# compiled from, stripped from a copy first).
set(program "${prefix}/bin/neuroshard")
set(inspected "${root}/neuroshard-inspected")
file(COPY_FILE "${program}" "${inspected}")
if(OBJCOPY)
  run_step("strip the debug information of a copy" ${OBJCOPY} --strip-debug "${inspected}")
endif()
string(REGEX REPLACE "([][+.*()^$?|\\\\])" "\\\\\\1" source_pattern "${SOURCE_DIR}")
file(STRINGS "${inspected}" source_paths REGEX "${source_pattern}")
if(SANITIZED)
  list(FILTER source_paths EXCLUDE REGEX "^${source_pattern}/[^ ]*\\.(c|cc|cpp|h|hpp)$")
endif()
if(source_paths)
  list(JOIN source_paths "\n  " listed)
  message(FATAL_ERROR "the installed program holds paths into the source tree ${SOURCE_DIR}:\n  ${listed}")
endif()

if(NOT RUN_MAIN_JOB)
  file(REMOVE_RECURSE "${root}")
  return()
endif()

# The main job from an empty folder; no NEUROSHARD_DATA_DIR, so the program finds its data itself.
function(run_installed what)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=NEUROSHARD_DATA_DIR "${program}" ${ARGN}
                  WORKING_DIRECTORY "${empty}" RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "the installed `neuroshard ${ARGN}` (${what}) failed (${result}) in ${empty}:\n${output}\n${errors}")
  endif()
  set(output "${output}" PARENT_SCOPE)
  set(errors "${errors}" PARENT_SCOPE)
endfunction()

run_installed("the main job" vpr run)
string(FIND "${errors}" "${data}/configs/default.toml" named_config)
if(named_config LESS 0)
  message(FATAL_ERROR "the main job's log does not name the installed ${data}/configs/default.toml:\n${errors}")
endif()
foreach(out nordland-mini nordland-mini-recommended)
  set(results "${empty}/neuroshard-out/${out}/results.json")
  if(NOT EXISTS "${results}")
    message(FATAL_ERROR "the main job wrote no ${results}:\n${output}")
  endif()
  file(READ "${results}" text)
  string(FIND "${text}" "${SOURCE_DIR}" from_source)
  if(from_source GREATER_EQUAL 0)
    message(FATAL_ERROR "${results} names a path under the source tree ${SOURCE_DIR}")
  endif()
endforeach()
foreach(stream output errors)
  string(FIND "${${stream}}" "${SOURCE_DIR}" from_source)
  if(from_source GREATER_EQUAL 0)
    message(FATAL_ERROR "the main job's ${stream} names a path under the source tree ${SOURCE_DIR}:\n${${stream}}")
  endif()
endforeach()
message(STATUS "the installed main job, from ${empty}:\n${output}")

run_installed("a chip profile" hw compile --model neuroshard-out/nordland-mini/experts --profile loihi1 --out hw)
if(NOT EXISTS "${empty}/hw")
  message(FATAL_ERROR "the installed `hw compile` wrote nothing to ${empty}/hw:\n${output}")
endif()

file(REMOVE_RECURSE "${root}")
