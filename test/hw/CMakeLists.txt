# The tests of this folder, one program; the expert fidelity test reads real images.
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
neuroshard_test(hw_tests SOURCES ${TESTS} LIBS neuroshard::hw neuroshard::ensemble opencv_imgcodecs opencv_imgproc)
