# One test program per test_*.cpp file.
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${TESTS})
  get_filename_component(name ${source} NAME_WE)
  neuroshard_test(ensemble_${name} SOURCES ${source} LIBS neuroshard::ensemble)
endforeach()
