#include "interruptible.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace neuroshard::python {

namespace {

// Thrown inside the running call once a stop was asked for; never reaches Python.
struct Stopped {};

}  // namespace

struct Interruptible::State {
  py::object progress;
  std::atomic<bool> stop{false};
  ~State() {
    py::gil_scoped_acquire locked;  // the callable may be released from a thread without the lock
    progress = py::object();
  }
};

Interruptible::Interruptible(py::object progress) : state_(std::make_shared<State>()) {
  if (!progress.is_none()) state_->progress = std::move(progress);
}

void Interruptible::report(const std::string& stage, std::size_t done, std::size_t total) const {
  if (state_->stop) throw Stopped{};
  if (!state_->progress) return;
  py::gil_scoped_acquire locked;
  state_->progress(stage, done, total);
}

void Interruptible::run(const std::function<void()>& call) const {
  state_->stop = false;
  std::exception_ptr error;
  std::optional<py::error_already_set> signal;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  {
    py::gil_scoped_release unlocked;
    std::thread worker([&] {
      try {
        call();
      } catch (const Stopped&) {
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (signal) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire locked;
        if (PyErr_CheckSignals() != 0) {
          signal.emplace();  // takes the raised exception (KeyboardInterrupt) until the call has stopped
          state_->stop = true;
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (signal) throw std::move(*signal);
  if (error) std::rethrow_exception(error);
}

}  // namespace neuroshard::python
