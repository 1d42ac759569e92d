#include "neuroshard/core/data_directory.hpp"

#include <cstdlib>
#include <string>
#include <system_error>

#include "neuroshard/core/error.hpp"

namespace neuroshard {

namespace fs = std::filesystem;

namespace {

// The data folder relative to a prefix (CMAKE_INSTALL_DATADIR/neuroshard), and the one of the
// prefix the build was configured with.
const fs::path kRelative = fs::path(NEUROSHARD_INSTALL_DATADIR) / "neuroshard";
const fs::path kConfiguredPrefix = fs::path(NEUROSHARD_INSTALL_FULL_DATADIR) / "neuroshard";

fs::path running_program() {
  std::error_code error;
  fs::path program = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : program;
}

}  // namespace

fs::path data_directory() {
  if (const char* named = std::getenv("NEUROSHARD_DATA_DIR"); named != nullptr && *named != '\0') {
    if (!fs::is_directory(named))
      throw Error(fmt::format("NEUROSHARD_DATA_DIR = {}: no such folder (it names neuroshard's data folder, "
                              "<prefix>/{})", named, kRelative.string()));
    return named;
  }
  const fs::path program = running_program();
  for (fs::path dir = program.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::is_directory(dir / kRelative)) return dir / kRelative;
    if (dir == dir.root_path()) break;
  }
  if (fs::is_directory(kConfiguredPrefix)) return kConfiguredPrefix;
  throw Error(fmt::format("cannot find neuroshard's data folder (configurations, embedded data, hardware profiles): "
                          "no {} in the folders above the program {}, and no {}; set NEUROSHARD_DATA_DIR to it",
                          kRelative.string(), program.empty() ? "(unknown)" : program.string(),
                          kConfiguredPrefix.string()));
}

}  // namespace neuroshard
