#pragma once
// Running the built neuroshard program from a test: in the foreground to completion, or in the
// background to be signalled. Its stdout and stderr go to files, read back when it has ended.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace neuroshard::testing {

inline const std::filesystem::path kProgram = NEUROSHARD_PROGRAM;

struct Finished {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
  std::string out, err;

  // The lines of stderr that are not log lines ("[hh:mm:ss] level ...").
  std::vector<std::string> message_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line.front() != '[') lines.push_back(line);
    return lines;
  }
};

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Program {
 public:
  // Starts `neuroshard args...` with stdout and stderr in files under `logs` (created).
  Program(const std::vector<std::string>& args, const std::filesystem::path& logs)
      : Program(kProgram, args, logs) {}
  // Starts `executable args...` (for example a launcher that starts neuroshard).
  Program(const std::filesystem::path& executable, const std::vector<std::string>& args,
          const std::filesystem::path& logs)
      : logs_(logs) {
    std::filesystem::create_directories(logs_);
    std::vector<std::string> argv_text{executable.string()};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    const std::string out = (logs_ / "stdout").string(), err = (logs_ / "stderr").string();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out_fd < 0 || err_fd < 0) ::_exit(127);
      ::dup2(out_fd, STDOUT_FILENO);
      ::dup2(err_fd, STDERR_FILENO);
      std::vector<char*> argv;
      for (std::string& a : argv_text) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  ~Program() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  void send(int signal_number) const { ::kill(pid_, signal_number); }
  bool running() {
    if (waited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      record(status);
      return false;
    }
    return true;
  }

  // Waits for the end (killing the program after `timeout`) and returns what it did.
  Finished wait(std::chrono::seconds timeout = std::chrono::seconds(600)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) {
        send(SIGKILL);
        int status = 0;
        ::waitpid(pid_, &status, 0);
        record(status);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    finished_.out = read_text(logs_ / "stdout");
    finished_.err = read_text(logs_ / "stderr");
    return finished_;
  }

 private:
  void record(int status) {
    waited_ = true;
    if (WIFEXITED(status)) finished_.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) finished_.signal = WTERMSIG(status);
  }

  std::filesystem::path logs_;
  pid_t pid_ = -1;
  bool waited_ = false;
  Finished finished_;
};

inline Finished run_program(const std::vector<std::string>& args, const std::filesystem::path& logs) {
  return Program(args, logs).wait();
}

}  // namespace neuroshard::testing
