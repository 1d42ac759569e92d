add_executable(neuroshard neuroshard.cpp vpr_command.cpp hw_command.cpp nir_command.cpp command_setup.cpp hardware_comparison.cpp progress_bar.cpp interrupt.cpp)
target_link_libraries(neuroshard PRIVATE neuroshard::ensemble neuroshard::hw neuroshard::nir CLI11::CLI11 spdlog::spdlog)
# With no --config the program runs the embedded default data set, found in the data folder
# beside the program (cmake/DataFiles.cmake), in the build tree as once installed.
install(TARGETS neuroshard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
