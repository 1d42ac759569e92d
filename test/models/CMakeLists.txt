# The tests of this folder, one program.
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
neuroshard_test(models_tests SOURCES ${TESTS} LIBS neuroshard::ensemble)
