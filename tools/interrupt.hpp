#pragma once
// Stopping a long run cleanly. The first SIGINT (Ctrl-C) or SIGTERM only sets a flag, which the
// program checks between two presentations: the expert or pass in progress is dropped, every file
// finished so far stays, nothing half-written is left, and the same command resumes. A second
// signal ends the program at once (the default action): files are written atomically, so even
// then no partial file can be taken for a finished one.
#include <stdexcept>
#include <string>

namespace neuroshard::tools {

// Thrown at the next check after a stop was asked for.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what = "interrupted") : std::runtime_error(what) {}
};

// Installs the handlers for SIGINT and SIGTERM for as long as it lives.
class InterruptHandler {
 public:
  InterruptHandler();
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
};

bool interrupt_requested();
// Throws Interrupted when a stop was asked for.
void throw_if_interrupted();

}  // namespace neuroshard::tools
