#pragma once
// A path whose file or folder, with everything in it, is removed when the object goes: at scope
// exit, or for a static at exit(), which libFuzzer's runs end with. Errors are ignored, since a
// destructor must not throw and whatever is left lies in the temporary folder. Needs no GoogleTest,
// so that the fuzz targets can use it too.
#include <filesystem>
#include <system_error>
#include <utility>

namespace neuroshard::test_support {

class RemovedPath {
 public:
  explicit RemovedPath(std::filesystem::path path) : path_(std::move(path)) {}
  ~RemovedPath() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  RemovedPath(const RemovedPath&) = delete;
  RemovedPath& operator=(const RemovedPath&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace neuroshard::test_support
