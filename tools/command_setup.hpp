#pragma once
// What the commands share: the options every command takes, a protocol's configuration as the
// command line gives it, and a run with progress reports that a first SIGINT or SIGTERM stops
// cleanly.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "neuroshard/ensemble/pipeline.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"
#include "interrupt.hpp"
#include "progress_bar.hpp"

namespace neuroshard::tools {

// The options of every command, so that a script can pass the same ones to each: --config,
// --data-root, --out, --threads, --no-progress and --verbose (-v). A command that has no use for
// one takes it and says so in its help.
struct CommonOptions {
  std::string config;     // "" : the embedded default data set
  std::string data_root;  // "" : the configuration's
  std::string out;        // "" : the command's default folder
  int threads = -1;       // < 0: the configuration's
  bool no_progress = false;
};

struct CommonHelp {
  std::string config = "Protocol configuration (.toml or .json); default: the embedded data set";
  std::string out = "Output folder";
  std::string threads = "Worker threads (0: all cores)";
  std::string progress = "No progress reports (on a terminal a progress bar, elsewhere one line per stage)";
};

struct CommonOptionHandles {
  CLI::Option* config;
  CLI::Option* data_root;
};

CommonOptionHandles add_common_options(CLI::App* command, CommonOptions& options, bool& verbose,
                                       const CommonHelp& help = {});

// The file of --config, or the embedded default data set's when the option is not given
// (configs/default.toml in the data folder: data_directory(), core/data_directory.hpp).
std::filesystem::path config_path(const std::string& config_option);

// The recommended method's configuration beside the default one (configs/recommended/): its
// method sections are the same for every protocol.
std::filesystem::path recommended_config_path();

// The protocol configuration in `file`, its data paths relative to --data-root when that is given,
// with the worker threads of --threads when that is given (>= 0).
ensemble::ProtocolConfig load_command_config(const std::filesystem::path& file, const std::string& data_root_option,
                                             int threads_option);

// A long run whose output goes to `out`: progress reported (progress_bar.hpp), a line of the
// stages' times at the end, and a stop asked for by SIGINT or SIGTERM taking effect at the next
// progress report.
class InterruptibleRun {
 public:
  InterruptibleRun(bool show_progress, std::filesystem::path out);

  // For the pipeline: reports come after every presentation, the place to stop.
  ensemble::StageProgress progress() const;

  // Runs `stages` with the signal handlers installed (from now until this object ends). The bar
  // is closed either way; a stop is thrown again as Interrupted saying where the finished files
  // are kept and how to resume.
  void run(const std::function<void()>& stages);

 private:
  std::shared_ptr<ProgressBar> bar_;
  std::filesystem::path out_;
  std::optional<InterruptHandler> interrupts_;
};

}  // namespace neuroshard::tools
