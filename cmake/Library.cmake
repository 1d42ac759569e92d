# neuroshard_library(<folder> SOURCES ... PUBLIC_DEPENDS ... PRIVATE_DEPENDS ...): one library per
# folder, exported as neuroshard::<folder> (the package's component <folder>, in its own export
# set, so that the package config imports only the components asked for), headers under
# <folder>/include.
function(neuroshard_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(neuroshard_${name} ${ARG_SOURCES})
  add_library(neuroshard::${name} ALIAS neuroshard_${name})
  set_target_properties(neuroshard_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME neuroshard_${name}
                                                      POSITION_INDEPENDENT_CODE ON)
  target_include_directories(neuroshard_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(neuroshard_${name} PUBLIC neuroshard_flags ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  set_property(GLOBAL APPEND PROPERTY NEUROSHARD_COMPONENTS ${name})
  install(TARGETS neuroshard_${name} EXPORT neuroshard_${name}_targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
