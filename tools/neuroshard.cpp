// The neuroshard command-line program: `neuroshard vpr ...` (place recognition), `neuroshard nir
// ...` (NIR graph files) and, where built, `neuroshard hw ...` (hardware mapping). Argument parsing
// and output only; the work is in the libraries.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>
#include <string>

#include "neuroshard/core/error.hpp"
#include "hw_command.hpp"
#include "interrupt.hpp"
#include "nir_command.hpp"
#include "one_line.hpp"
#include "vpr_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"neuroshard: spiking-network simulator"};
  app.require_subcommand(1);
  bool verbose = false;
  neuroshard::tools::add_vpr_command(app, verbose);
  neuroshard::tools::add_hw_command(app, verbose);
  neuroshard::tools::add_nir_command(app, verbose);
  app.parse_complete_callback([&] { spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info); });
  // Log lines go to stderr with the errors; stdout carries only the results.
  spdlog::set_default_logger(spdlog::stderr_color_mt("neuroshard"));
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  // Every failure ends with one line on stderr that says what is wrong, and a non-zero status:
  // 2 for a mistake on the command line, 1 for anything else, 130 when interrupted.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "neuroshard: error: " << neuroshard::tools::one_line(e.what()) << " (see --help)\n";
    return 2;
  } catch (const neuroshard::tools::Interrupted& e) {
    std::cerr << "neuroshard: " << neuroshard::tools::one_line(e.what()) << "\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "neuroshard: error: " << neuroshard::tools::one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
