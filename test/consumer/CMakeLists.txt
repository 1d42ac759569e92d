# The installed package works for another project: install this build tree into a fresh prefix,
# then configure, build and run project/ against it with find_package(neuroshard).
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_TREE=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
