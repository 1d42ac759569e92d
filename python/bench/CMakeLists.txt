# The C++ half of the Python-versus-C++ speed comparison (presentation_speed.py).
add_executable(python_presentation_speed presentation_speed.cpp)
target_link_libraries(python_presentation_speed PRIVATE neuroshard::models opencv_imgcodecs opencv_imgproc)
