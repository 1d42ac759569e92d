#include "interrupt.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace neuroshard::tools {

namespace {

std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

constexpr int kSignals[] = {SIGINT, SIGTERM};
struct sigaction previous[2];

void on_signal(int) {
  requested.store(true);
  // Only async-signal-safe calls here: write(2), no stdio.
  constexpr char kMessage[] =
      "\nneuroshard: stopping after the current step (finished files are kept); signal again to abort\n";
  [[maybe_unused]] const auto ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
}

}  // namespace

InterruptHandler::InterruptHandler() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the handler runs once, a second signal takes the default action and ends the
  // program. SA_RESTART: system calls interrupted by the first one carry on.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &action, &previous[i]);
}

InterruptHandler::~InterruptHandler() {
  for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &previous[i], nullptr);
}

bool interrupt_requested() { return requested.load(); }

void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted();
}

}  // namespace neuroshard::tools
