#pragma once
// Where neuroshard's data files are: the protocol configurations (configs/), the embedded data
// sets (data/) and the hardware profiles (profiles/), in one folder, <prefix>/share/neuroshard
// once installed. Programs find it from their own location, so an installation can be moved and
// never reads the source tree it was built from.
#include <filesystem>

namespace neuroshard {

// The data folder: the one NEUROSHARD_DATA_DIR names if that is set; else the nearest
// share/neuroshard in the folders above the running program (<prefix>/share/neuroshard for
// <prefix>/bin/neuroshard; the build tree has its own, linked to the source's files); else above
// the shared object holding this code (the Python module, run by python3); else the installation
// prefix configured at build time. Throws Error saying where it looked.
std::filesystem::path data_directory();

}  // namespace neuroshard
