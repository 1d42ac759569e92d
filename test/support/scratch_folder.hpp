#pragma once
// An empty folder of a test's own under the system's temporary folder, removed with everything in
// it when the test is done (a RemovedPath). Its name holds the tag, the process id and the running
// test's name, so that tests of one program and programs run side by side by ctest never share one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "removed_path.hpp"

namespace neuroshard::test_support {

class ScratchFolder {
 public:
  explicit ScratchFolder(std::string_view tag) : folder_(std::filesystem::temp_directory_path() / name(tag)) {
    std::filesystem::remove_all(path());  // left by a killed run of the same process id
    std::filesystem::create_directories(path());
  }

  const std::filesystem::path& path() const { return folder_.path(); }

 private:
  static std::string name(std::string_view tag) {
    std::string name = "neuroshard-" + std::string(tag) + "-" + std::to_string(::getpid());
    if (const auto* test = ::testing::UnitTest::GetInstance()->current_test_info())
      name += std::string("-") + test->test_suite_name() + "-" + test->name();
    for (char& c : name)
      if (c == '/') c = '_';  // parameterised tests are named Suite/Test/N
    return name;
  }

  RemovedPath folder_;
};

}  // namespace neuroshard::test_support
