#pragma once
// `neuroshard nir <command>`: run a NIR graph file on an input raster, and write networks and
// trained experts as NIR graph files (docs/nir.md).
#include <CLI/CLI.hpp>

namespace neuroshard::tools {

void add_nir_command(CLI::App& app, bool& verbose);

}  // namespace neuroshard::tools
