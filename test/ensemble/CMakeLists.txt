# The tests of this folder, one program.
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
neuroshard_test(ensemble_tests SOURCES ${TESTS} LIBS neuroshard::ensemble)
# The report test decodes the pictures it wrote.
target_link_libraries(ensemble_tests PRIVATE opencv_imgcodecs)
