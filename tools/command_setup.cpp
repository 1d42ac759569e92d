#include "command_setup.hpp"

#include <fmt/format.h>

#include <utility>

#include "neuroshard/core/data_directory.hpp"

namespace neuroshard::tools {

namespace fs = std::filesystem;

fs::path config_path(const std::string& config_option) {
  return config_option.empty() ? data_directory() / "configs" / "default.toml" : fs::path(config_option);
}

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
  bar_->finish();
}

}  // namespace neuroshard::tools
