#include "progress_bar.hpp"

#include <fmt/format.h>

namespace neuroshard::tools {

namespace {
std::string duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60) : fmt::format("{}m{:02d}s", s / 60, s % 60);
}
}  // namespace

void ProgressBar::update(const std::string& stage, std::size_t done, std::size_t total) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (stage != stage_) {
    finish();
    stage_ = stage;
    started_ = now;
  }
  if (done < total && now - drawn_ < std::chrono::milliseconds(200)) return;
  drawn_ = now;
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  const std::string eta = done > 0 && done < total ? duration(elapsed / fraction - elapsed) : "--";
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::fprintf(stderr, "\r%-20s [%s%s] %5.1f%% %zu/%zu  elapsed %s  ETA %s   ", stage.c_str(),
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(kWidth - filled), ' ').c_str(), 100.0 * fraction, done, total,
               duration(elapsed).c_str(), eta.c_str());
  std::fflush(stderr);
  open_ = true;
}

void ProgressBar::finish() {
  if (open_) std::fputc('\n', stderr);
  open_ = false;
  stage_.clear();
}

}  // namespace neuroshard::tools
