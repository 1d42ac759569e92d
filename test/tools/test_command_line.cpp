// What every command of the program shares: the same common options, an --out that names a file
// refused on the command line, and progress reports that suit where stderr goes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/scratch_folder.hpp"
#include "program.hpp"

namespace neuroshard::testing {
namespace {

namespace fs = std::filesystem;

const std::vector<std::vector<std::string>> kCommands{{"vpr"},           {"vpr", "run"},      {"vpr", "train"},
                                                      {"vpr", "record"}, {"vpr", "calibrate"}, {"vpr", "evaluate"},
                                                      {"hw", "compile"}, {"hw", "compare"}};

std::vector<std::string> with(std::vector<std::string> command, const std::vector<std::string>& more) {
  command.insert(command.end(), more.begin(), more.end());
  return command;
}

TEST(CommandLine, EveryCommandTakesTheCommonOptions) {
  const test_support::ScratchFolder scratch("common-options");
  for (const auto& command : kCommands) {
    const Finished help = run_program(with(command, {"--help"}), scratch.path() / "logs");
    ASSERT_EQ(help.exit_code, 0) << help.err;
    for (const char* option : {"--config", "--data-root", "--out", "--threads", "--no-progress", "--verbose"})
      EXPECT_NE(help.out.find(option), std::string::npos) << command.back() << " --help lacks " << option;
  }
  // hw compile takes --no-progress and --threads like the others (it has no use for them).
  const Finished compile = run_program({"hw", "compile", "--model", scratch.path().string(), "--out",
                                        (scratch.path() / "hw").string(), "--no-progress", "--threads", "2"},
                                       scratch.path() / "logs");
  EXPECT_EQ(compile.exit_code, 1) << compile.err;  // the folder holds no experts: refused by name, not by option
  EXPECT_NE(compile.err.find("holds no trained expert"), std::string::npos) << compile.err;
}

TEST(CommandLine, AnOutThatNamesAFileIsRefusedByEveryCommand) {
  const test_support::ScratchFolder scratch("out-file");
  const fs::path file = scratch.path() / "results";
  std::ofstream(file) << "a file\n";
  for (const auto& command : kCommands) {
    std::vector<std::string> args = with(command, {"--out", file.string()});
    if (command.back() == "compile") args = with(args, {"--model", scratch.path().string()});
    const Finished f = run_program(args, scratch.path() / "logs");
    EXPECT_EQ(f.exit_code, 2) << command.back() << ": " << f.err;
    EXPECT_NE(f.err.find("'" + file.string() + "' is a file; --out names an output folder"), std::string::npos)
        << command.back() << ": " << f.err;
  }
}

TEST(CommandLine, NirExportRefusesAFormNirCannotHoldSayingWhy) {
  const test_support::ScratchFolder scratch("nir-form");
  const fs::path expert = scratch.path() / "expert-0000.nsx";
  std::ofstream(expert) << "not read: the option is refused first\n";
  const Finished f = run_program({"nir", "export", "--expert", expert.string(), "--out",
                                  (scratch.path() / "expert.nir").string(), "--form", "conductance"},
                                 scratch.path() / "logs");
  EXPECT_EQ(f.exit_code, 2) << f.err;
  EXPECT_NE(f.err.find("--form: 'conductance': NIR has no conductance synapses"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "expert.nir"));
}

TEST(CommandLine, ToAFileProgressIsOneLinePerStageAndASummary) {
  const test_support::ScratchFolder scratch("progress-lines");
  CorridorConfig config{.protocol = "progress-lines", .test_end = 8, .excitatory = 20, .epochs = 1, .assignment_epochs = 1};
  const fs::path file = scratch.path() / "c.toml";
  std::ofstream(file) << config.text();
  // stderr is a file here: no bar, no carriage return.
  const Finished f = run_program({"vpr", "run", "--config", file.string(), "--out", (scratch.path() / "out").string(),
                                  "--threads", "1"},
                                 scratch.path() / "logs");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(f.err.find('\r'), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("\ntrain: 8 of 8 in "), std::string::npos) << f.err;  // 2 experts x 4 places x 1 epoch
  EXPECT_NE(f.err.find("\ntest queries: "), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("\ndone in "), std::string::npos) << f.err;
  // --no-progress: neither.
  const Finished quiet = run_program({"vpr", "evaluate", "--config", file.string(), "--out",
                                      (scratch.path() / "out").string(), "--threads", "1", "--no-progress"},
                                     scratch.path() / "logs");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("done in "), std::string::npos) << quiet.err;
  EXPECT_EQ(quiet.message_lines(), std::vector<std::string>{}) << quiet.err;
}

}  // namespace
}  // namespace neuroshard::testing
