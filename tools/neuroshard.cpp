// The neuroshard command-line program: `neuroshard vpr ...` (place recognition) and, where built,
// `neuroshard hw ...` (hardware mapping). Argument parsing and output only; the work is in the
// libraries.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "neuroshard/core/error.hpp"
#include "vpr_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"neuroshard: event-driven spiking-network simulator"};
  app.require_subcommand(1);
  bool verbose = false;
  neuroshard::tools::add_vpr_command(app, verbose);
  app.parse_complete_callback([&] { spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info); });
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "\nneuroshard: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
