#include "progress_bar.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>

namespace neuroshard::tools {

namespace {
std::string duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60) : fmt::format("{}m{:02d}s", s / 60, s % 60);
}
}  // namespace

ProgressBar::ProgressBar(bool enabled)
    : mode_(!enabled ? Mode::Off : isatty(fileno(stderr)) ? Mode::Bar : Mode::Lines), run_started_(Clock::now()) {}

void ProgressBar::update(const std::string& stage, std::size_t done, std::size_t total) {
  if (mode_ == Mode::Off) return;
  const auto now = Clock::now();
  if (!open_ || stage != stage_) {
    finish();
    stage_ = stage;
    started_ = now;
    open_ = true;
  }
  done_ = done;
  total_ = total;
  if (mode_ == Mode::Lines) return;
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
}

void ProgressBar::finish() {
  if (!open_) return;
  open_ = false;
  const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
  const auto known = std::find_if(seconds_.begin(), seconds_.end(), [&](const auto& s) { return s.first == stage_; });
  if (known == seconds_.end())
    seconds_.emplace_back(stage_, elapsed);
  else
    known->second += elapsed;
  if (mode_ == Mode::Bar) std::fputc('\n', stderr);
  // A stage with nothing to do (its files were already there) says nothing.
  if (mode_ == Mode::Lines && total_ > 0)
    std::fprintf(stderr, "%s: %zu of %zu in %s\n", stage_.c_str(), done_, total_, duration(elapsed).c_str());
  std::fflush(stderr);
}

void ProgressBar::finish_run() {
  finish();
  if (mode_ == Mode::Off) return;
  std::string stages;
  for (const auto& [stage, seconds] : seconds_) stages += fmt::format("{}{} {}", stages.empty() ? "" : ", ", stage, duration(seconds));
  const double all = std::chrono::duration<double>(Clock::now() - run_started_).count();
  std::fprintf(stderr, "done in %s%s%s\n", duration(all).c_str(), stages.empty() ? "" : ": ", stages.c_str());
  std::fflush(stderr);
}

}  // namespace neuroshard::tools
