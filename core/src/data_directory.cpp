#include "neuroshard/core/data_directory.hpp"

#include <dlfcn.h>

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

// The file this code was loaded from: the program itself when it links neuroshard statically, or
// the shared object that holds it (the Python extension module).
fs::path loaded_object() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&running_program), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code error;
  const fs::path object = fs::canonical(info.dli_fname, error);
  return error ? fs::path() : object;
}

// The nearest <dir>/share/neuroshard in the folders above `file`, or "".
fs::path above(const fs::path& file) {
  for (fs::path dir = file.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::is_directory(dir / kRelative)) return dir / kRelative;
    if (dir == dir.root_path()) break;
  }
  return {};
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
  if (fs::path found = above(program); !found.empty()) return found;
  const fs::path object = loaded_object();
  if (fs::path found = above(object); !found.empty()) return found;
  if (fs::is_directory(kConfiguredPrefix)) return kConfiguredPrefix;
  throw Error(fmt::format("cannot find neuroshard's data folder (configurations, embedded data, hardware profiles): "
                          "no {} in the folders above the program {} or above {}, and no {}; set NEUROSHARD_DATA_DIR "
                          "to it",
                          kRelative.string(), program.empty() ? "(unknown)" : program.string(),
                          object.empty() ? "(unknown)" : object.string(), kConfiguredPrefix.string()));
}

}  // namespace neuroshard
