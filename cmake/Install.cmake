# Installs the libraries, their headers and an exported CMake package so that another project can
# find_package(neuroshard) and link neuroshard::core / neuroshard::models.
include(CMakePackageConfigHelpers)
set(NEUROSHARD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/neuroshard)
install(EXPORT neuroshardTargets NAMESPACE neuroshard:: DESTINATION ${NEUROSHARD_CMAKE_DIR})
configure_package_config_file(cmake/neuroshardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfig.cmake INSTALL_DESTINATION ${NEUROSHARD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/neuroshardConfigVersion.cmake
        DESTINATION ${NEUROSHARD_CMAKE_DIR})
