# neuroshard_library(<folder> SOURCES ... DEPENDS ...): one library per folder, exported as
# neuroshard::<folder>, headers under <folder>/include.
function(neuroshard_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(neuroshard_${name} ${ARG_SOURCES})
  add_library(neuroshard::${name} ALIAS neuroshard_${name})
  set_target_properties(neuroshard_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME neuroshard_${name}
                                                      POSITION_INDEPENDENT_CODE ON)
  target_include_directories(neuroshard_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(neuroshard_${name} PUBLIC neuroshard_flags ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  install(TARGETS neuroshard_${name} EXPORT neuroshardTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
