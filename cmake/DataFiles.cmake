# The data files programs read at run time: the protocol configurations, the embedded data sets
# and the hardware profiles. Installed to <prefix>/share/neuroshard/{configs,data,profiles}, and
# laid out the same way in the build tree (<build>/share/neuroshard, links to the source's
# folders), where data_directory() (core/data_directory.hpp) finds them from the program's own
# location in both cases. No program has a path into the source tree built in.
set(NEUROSHARD_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/neuroshard)
set(NEUROSHARD_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/${NEUROSHARD_DATA_SUBDIR})
set(neuroshard_data_folders configs ${PROJECT_SOURCE_DIR}/configs data ${PROJECT_SOURCE_DIR}/data)
if(EXISTS ${PROJECT_SOURCE_DIR}/hw/profiles)
  list(APPEND neuroshard_data_folders profiles ${PROJECT_SOURCE_DIR}/hw/profiles)
endif()
file(MAKE_DIRECTORY ${NEUROSHARD_BUILD_DATA_DIR})
while(neuroshard_data_folders)
  list(POP_FRONT neuroshard_data_folders name source)
  file(CREATE_LINK ${source} ${NEUROSHARD_BUILD_DATA_DIR}/${name} SYMBOLIC)
  install(DIRECTORY ${source}/ DESTINATION ${NEUROSHARD_DATA_SUBDIR}/${name})
endwhile()
