#pragma once
// `neuroshard hw <command>`: compile trained experts to a chip's cores, and compare the float
// ensemble with its fixed-point emulation on a protocol's test queries.
#include <CLI/CLI.hpp>

namespace neuroshard::tools {

void add_hw_command(CLI::App& app, bool& verbose);

}  // namespace neuroshard::tools
