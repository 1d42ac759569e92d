#pragma once
// An empty folder of a test's own under the system's temporary folder, removed with everything in
// it when the test is done. Its name holds the tag, the process id and the running test's name,
// so that tests of one program and programs run side by side by ctest never share one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace neuroshard::test_support {

class ScratchFolder {
 public:
  explicit ScratchFolder(std::string_view tag) : path_(std::filesystem::temp_directory_path() / name(tag)) {
    std::filesystem::remove_all(path_);  // left by a killed run of the same process id
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;  // a destructor must not throw; what is left is in the temporary folder
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  static std::string name(std::string_view tag) {
    std::string name = "neuroshard-" + std::string(tag) + "-" + std::to_string(::getpid());
    if (const auto* test = ::testing::UnitTest::GetInstance()->current_test_info())
      name += std::string("-") + test->test_suite_name() + "-" + test->name();
    for (char& c : name)
      if (c == '/') c = '_';  // parameterised tests are named Suite/Test/N
    return name;
  }

  std::filesystem::path path_;
};

}  // namespace neuroshard::test_support
