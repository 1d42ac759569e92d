# One test program per test_*.cpp file.
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${TESTS})
  get_filename_component(name ${source} NAME_WE)
  neuroshard_test(ensemble_${name} SOURCES ${source} LIBS neuroshard::ensemble)
endforeach()
# The report test decodes the pictures it wrote.
if(TARGET ensemble_test_report)
  target_link_libraries(ensemble_test_report PRIVATE opencv_imgcodecs)
endif()
