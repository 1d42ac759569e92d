#include "command_setup.hpp"

#include <fmt/format.h>

#include <utility>

#include "neuroshard/core/data_directory.hpp"

namespace neuroshard::tools {

namespace fs = std::filesystem;

CommonOptionHandles add_common_options(CLI::App* command, CommonOptions& options, bool& verbose,
                                       const CommonHelp& help) {
  // An --out that names a file would fail later, at the first file written into it.
  const CLI::Validator folder_or_new(
      [](std::string& value) {
        std::error_code error;
        if (fs::exists(value, error) && !fs::is_directory(value, error))
          return fmt::format("'{}' is a file; --out names an output folder (made when missing)", value);
        return std::string();
      },
      "FOLDER");
  CommonOptionHandles handles{};
  handles.config = command->add_option("--config", options.config, help.config)->check(CLI::ExistingFile);
  handles.data_root = command->add_option("--data-root", options.data_root,
                                          "Folder the configuration's data paths are relative to")
                          ->check(CLI::ExistingDirectory);
  command->add_option("--out", options.out, help.out)->check(folder_or_new);
  command->add_option("--threads", options.threads, help.threads)->check(CLI::Range(0, 1024));
  command->add_flag("--no-progress", options.no_progress, help.progress);
  command->add_flag("--verbose,-v", verbose, "More log output");
  return handles;
}

fs::path config_path(const std::string& config_option) {
  return config_option.empty() ? data_directory() / "configs" / "default.toml" : fs::path(config_option);
}

fs::path recommended_config_path() { return config_path("").parent_path() / "recommended" / "nordland-mini.toml"; }

ensemble::ProtocolConfig load_command_config(const fs::path& file, const std::string& data_root_option,
                                             int threads_option) {
  std::optional<fs::path> data_root;
  if (!data_root_option.empty()) data_root = data_root_option;
  ensemble::ProtocolConfig config = ensemble::load_protocol_config(file, data_root);
  if (threads_option >= 0) config.threads = static_cast<unsigned>(threads_option);
  return config;
}

InterruptibleRun::InterruptibleRun(bool show_progress, fs::path out)
    : bar_(std::make_shared<ProgressBar>(show_progress)), out_(std::move(out)) {}

ensemble::StageProgress InterruptibleRun::progress() const {
  return [bar = bar_](const std::string& stage, std::size_t done, std::size_t total) {
    throw_if_interrupted();
    bar->update(stage, done, total);
  };
}

void InterruptibleRun::run(const std::function<void()>& stages) {
  interrupts_.emplace();
  try {
    stages();
  } catch (const Interrupted&) {
    bar_->finish();
    throw Interrupted(fmt::format("interrupted; what was finished is kept in {}: run the same command again to resume",
                                  out_.string()));
  }
  bar_->finish_run();
}

}  // namespace neuroshard::tools
