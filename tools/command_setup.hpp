#pragma once
// What the commands that run a protocol share: its configuration as the command line gives it,
// and a pipeline run with a progress bar that a first SIGINT or SIGTERM stops cleanly.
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

// The file of --config, or the embedded default data set's when the option is not given
// (configs/default.toml in the data folder: data_directory(), core/data_directory.hpp).
std::filesystem::path config_path(const std::string& config_option);

// The protocol configuration in `file`, its data paths relative to --data-root when that is given,
// with the worker threads of --threads when that is given (>= 0).
ensemble::ProtocolConfig load_command_config(const std::filesystem::path& file, const std::string& data_root_option,
                                             int threads_option);

// A long run whose output goes to `out`: progress shown on one bar, and a stop asked for by
// SIGINT or SIGTERM taking effect at the next progress report.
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
