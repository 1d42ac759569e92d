#pragma once
// A one-line progress bar with rate and ETA on stderr, redrawn at most a few times a second.
#include <chrono>
#include <cstdio>
#include <string>

namespace neuroshard::tools {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  ~ProgressBar() { finish(); }

  void update(const std::string& stage, std::size_t done, std::size_t total);
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  std::string stage_;
  Clock::time_point started_{}, drawn_{};
  bool open_ = false;
};

}  // namespace neuroshard::tools
