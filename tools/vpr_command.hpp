#pragma once
// `neuroshard vpr <stage>`: options of the place-recognition stages.
#include <CLI/CLI.hpp>

namespace neuroshard::tools {

void add_vpr_command(CLI::App& app, bool& verbose);

}  // namespace neuroshard::tools
