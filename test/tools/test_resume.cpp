// Resuming an interrupted run: `neuroshard vpr run` is stopped in the middle of training (SIGINT,
// then SIGKILL in a second test) once at least one expert is on disk; the same command run again
// continues from the finished experts and ends with the results of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "neuroshard/ensemble/model_file.hpp"
#include "program.hpp"

namespace neuroshard::testing {
namespace {

namespace fs = std::filesystem;

// Three test experts of 80 neurons, 5 epochs each: long enough (most of a second per expert)
// to be caught in the middle of training.
std::string resume_config_text() { return CorridorConfig{.protocol = "resume", .seed = 9}.text(); }

constexpr int kExperts = 3;

fs::path expert_file(const fs::path& out, int block) {
  return out / "experts" / ("expert-000" + std::to_string(block) + ".nsx");
}

int experts_on_disk(const fs::path& out) {
  int n = 0;
  for (int block = 0; block < kExperts; ++block) n += fs::exists(expert_file(out, block));
  return n;
}

std::vector<fs::path> temporary_files(const fs::path& folder) {
  std::vector<fs::path> found;
  if (!fs::exists(folder)) return found;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.path().extension() == ".tmp") found.push_back(entry.path());
  return found;
}

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("neuroshard-resume-" + std::to_string(::getpid()));
    fs::remove_all(suite_);
    fs::create_directories(suite_);
    std::ofstream(suite_ / "resume.toml") << resume_config_text();
    const Finished whole = run_program(arguments(suite_ / "uninterrupted"), suite_ / "logs-uninterrupted");
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
  }
  static void TearDownTestSuite() { fs::remove_all(suite_); }

  static std::vector<std::string> arguments(const fs::path& out) {
    return {"vpr", "run", "--config", (suite_ / "resume.toml").string(), "--out", out.string(), "--threads", "1",
            "--no-progress"};
  }

  // Starts the run, stops it with `signal_number` once the first expert is saved, and returns how
  // it ended.
  Finished interrupt(const fs::path& out, int signal_number) {
    Program program(arguments(out), out.string() + "-logs-interrupted");
    while (experts_on_disk(out) == 0 && program.running()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (program.running()) program.send(signal_number);
    return program.wait();
  }

  // The interrupted folder resumed to the end must equal the uninterrupted one.
  void resume_and_compare(const fs::path& out, int experts_before) {
    const Finished resumed = run_program(arguments(out), out.string() + "-logs-resumed");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    // The finished experts were kept, not trained again.
    EXPECT_NE(resumed.err.find(fmt::format("train: {} experts, {} already trained", kExperts, experts_before)),
              std::string::npos)
        << resumed.err;
    for (int block = 0; block < kExperts; ++block)
      EXPECT_EQ(read_text(expert_file(out, block)), read_text(expert_file(suite_ / "uninterrupted", block)))
          << "expert " << block;
    EXPECT_EQ(results_without_timings(out / "results.json"),
              results_without_timings(suite_ / "uninterrupted" / "results.json"));
    EXPECT_TRUE(temporary_files(out).empty());
  }

  static fs::path suite_;
};

fs::path Resume::suite_;

TEST_F(Resume, AfterSigintTheSameCommandContinuesToTheSameResults) {
  const fs::path out = suite_ / "sigint";
  const Finished stopped = interrupt(out, SIGINT);
  // Stopped cleanly: status 130, one line saying where the finished work is.
  EXPECT_EQ(stopped.signal, 0);
  EXPECT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("neuroshard: interrupted; what was finished is kept in " + out.string()), std::string::npos)
      << stopped.err;
  const int kept = experts_on_disk(out);
  ASSERT_GE(kept, 1);
  ASSERT_LT(kept, kExperts) << "training had finished before the signal: nothing was interrupted";
  EXPECT_TRUE(temporary_files(out).empty()) << "a clean stop leaves no temporary file";
  EXPECT_FALSE(fs::exists(out / "results.json"));
  // What is on disk is complete and loads.
  for (int block = 0; block < kept; ++block) EXPECT_NO_THROW(ensemble::load_expert(expert_file(out, block), 0));
  resume_and_compare(out, kept);
}

TEST_F(Resume, AfterSigkillTheSameCommandContinuesToTheSameResults) {
  const fs::path out = suite_ / "sigkill";
  const Finished killed = interrupt(out, SIGKILL);
  EXPECT_EQ(killed.signal, SIGKILL);
  const int kept = experts_on_disk(out);
  ASSERT_GE(kept, 1);
  ASSERT_LT(kept, kExperts) << "training had finished before the signal: nothing was interrupted";
  EXPECT_FALSE(fs::exists(out / "results.json"));
  // A kill can only leave a partial temporary file, never a partial expert: every expert file loads,
  // and a leftover temporary file is not one the pipeline reads.
  for (int block = 0; block < kept; ++block) EXPECT_NO_THROW(ensemble::load_expert(expert_file(out, block), 0));
  for (const fs::path& tmp : temporary_files(out)) EXPECT_EQ(tmp.extension(), ".tmp");
  resume_and_compare(out, kept);
}

TEST_F(Resume, APartialTemporaryFileFromACrashIsNeverTakenForAnExpert) {
  const fs::path out = suite_ / "crash";
  fs::create_directories(out / "experts");
  // What a crash in the middle of writing expert 1 would leave: half of its bytes, under the
  // temporary name.
  const std::string bytes = read_text(expert_file(suite_ / "uninterrupted", 1));
  std::ofstream(expert_file(out, 1).string() + ".tmp", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(ensemble::load_expert(expert_file(out, 1).string() + ".tmp", 0), ensemble::ModelFileError);
  resume_and_compare(out, 0);
}

}  // namespace
}  // namespace neuroshard::testing
