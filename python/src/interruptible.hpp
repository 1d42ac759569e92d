#pragma once
// Long C++ calls (pipeline stages, training, answering) run without the interpreter lock and stay
// stoppable: the call runs on a thread of its own while the calling thread waits and lets Python
// handle its signals. A Ctrl-C asks the call to stop at its next progress report (between two
// presentations, where the pipeline keeps every finished file), and KeyboardInterrupt is raised
// once it has. The progress callable of the caller, if any, is called with the lock held.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "bindings.hpp"

namespace neuroshard::python {

class Interruptible {
 public:
  // `progress` may be None.
  explicit Interruptible(py::object progress = py::none());

  // Where the running call reports (stage, done, total): calls the progress callable, and throws
  // to end the call when a stop was asked for.
  void report(const std::string& stage, std::size_t done, std::size_t total) const;

  // Runs `call` as described above; rethrows its exception, or raises the signal's.
  void run(const std::function<void()>& call) const;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

}  // namespace neuroshard::python
