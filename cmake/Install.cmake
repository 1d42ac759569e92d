# Installs the libraries, their headers and an exported CMake package so that another project can
# find_package(neuroshard [COMPONENTS core models ensemble hw]) and link neuroshard::<component>.
# Each component has its own targets file; the package config (neuroshardConfig.cmake.in) finds
# the dependencies of the components asked for and of those they link, and nothing else.
include(CMakePackageConfigHelpers)
set(NEUROSHARD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/neuroshard)
get_property(NEUROSHARD_COMPONENTS GLOBAL PROPERTY NEUROSHARD_COMPONENTS)
foreach(component IN LISTS NEUROSHARD_COMPONENTS)
  install(EXPORT neuroshard_${component}_targets NAMESPACE neuroshard:: FILE neuroshard-${component}-targets.cmake
          DESTINATION ${NEUROSHARD_CMAKE_DIR})
endforeach()
configure_package_config_file(cmake/neuroshardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfig.cmake INSTALL_DESTINATION ${NEUROSHARD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfigVersion.cmake
        DESTINATION ${NEUROSHARD_CMAKE_DIR})
