add_executable(neuroshard neuroshard.cpp vpr_command.cpp hw_command.cpp command_setup.cpp hardware_comparison.cpp progress_bar.cpp interrupt.cpp)
target_link_libraries(neuroshard PRIVATE neuroshard::ensemble neuroshard::hw CLI11::CLI11 spdlog::spdlog)
# With no --config the program runs the embedded default data set of this source tree.
target_compile_definitions(neuroshard PRIVATE NEUROSHARD_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/configs/default.toml")
install(TARGETS neuroshard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
