# One test program per test_*.cpp file; the expert fidelity test reads real images.
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${TESTS})
  get_filename_component(name ${source} NAME_WE)
  neuroshard_test(hw_${name} SOURCES ${source} LIBS neuroshard::hw opencv_imgcodecs opencv_imgproc)
endforeach()
