#pragma once
// Progress of a long run on stderr. On a terminal: a one-line bar with rate and ETA, redrawn at
// most a few times a second. Anywhere else (a file, a pipe, a CI log): one line as each stage
// ends. Either way, finish_run() writes one line of the stages' times. Disabled: nothing.
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace neuroshard::tools {

class ProgressBar {
 public:
  // The bar when `enabled` and stderr is a terminal, stage lines when enabled otherwise.
  explicit ProgressBar(bool enabled);
  ~ProgressBar() { finish(); }

  void update(const std::string& stage, std::size_t done, std::size_t total);
  // Ends the stage in progress (its bar line or its stage line).
  void finish();
  // finish(), then "done in <time>: <stage> <time>, ..." (a stage that ran several times, summed).
  void finish_run();

 private:
  using Clock = std::chrono::steady_clock;
  enum class Mode { Off, Bar, Lines } mode_;
  std::string stage_;
  std::size_t done_ = 0, total_ = 0;
  Clock::time_point run_started_{}, started_{}, drawn_{};
  bool open_ = false;  // a stage is in progress
  std::vector<std::pair<std::string, double>> seconds_;  // per stage, in the order they first ran
};

}  // namespace neuroshard::tools
