// data_directory(): the folder NEUROSHARD_DATA_DIR names, else the nearest share/neuroshard above
// the running program (here the build tree's, which holds the configurations, the embedded data
// and the chip profiles), and a named error for a folder that does not exist.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "../support/error_message.hpp"
#include "neuroshard/core/data_directory.hpp"
#include "neuroshard/core/error.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Sets (or, with nullopt, unsets) NEUROSHARD_DATA_DIR for one test and restores it after.
class DataDirVariable {
 public:
  explicit DataDirVariable(const std::optional<std::string>& value) {
    if (const char* old = std::getenv(kName)) saved_ = old;
    if (value)
      ::setenv(kName, value->c_str(), 1);
    else
      ::unsetenv(kName);
  }
  ~DataDirVariable() {
    if (saved_)
      ::setenv(kName, saved_->c_str(), 1);
    else
      ::unsetenv(kName);
  }

 private:
  static constexpr const char* kName = "NEUROSHARD_DATA_DIR";
  std::optional<std::string> saved_;
};

TEST(DataDirectory, IsFoundAboveTheRunningProgram) {
  const DataDirVariable unset(std::nullopt);
  const fs::path found = neuroshard::data_directory();
  EXPECT_EQ(found.filename(), "neuroshard");
  EXPECT_EQ(found.parent_path().filename(), "share");
  const fs::path program = fs::read_symlink("/proc/self/exe");
  EXPECT_EQ(program.string().rfind(found.parent_path().parent_path().string(), 0), 0u)
      << found << " is not above " << program;
  for (const char* file : {"configs/default.toml", "data/nordland-mini/frames.txt", "profiles/loihi1.json"})
    EXPECT_TRUE(fs::exists(found / file)) << found / file;
}

TEST(DataDirectory, IsTheFolderTheEnvironmentNames) {
  const fs::path folder = fs::temp_directory_path() / "neuroshard-data-directory-test";
  fs::create_directories(folder);
  {
    const DataDirVariable named(folder.string());
    EXPECT_EQ(neuroshard::data_directory(), folder);
  }
  fs::remove_all(folder);
  const DataDirVariable missing(folder.string());
  EXPECT_THAT(neuroshard::test_support::message_of<neuroshard::Error>([] { (void)neuroshard::data_directory(); }),
              AllOf(HasSubstr("NEUROSHARD_DATA_DIR"), HasSubstr(folder.string()), HasSubstr("no such folder")));
}

}  // namespace
