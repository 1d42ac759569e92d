#pragma once
// What the tests of the built neuroshard program share: running it, in the foreground to
// completion or in the background to be signalled (its stdout and stderr go to files, read back
// when it has ended); the configuration of a small Corridor protocol; and a results file without
// what differs from run to run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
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

// A small protocol on the first Corridor places: calibration places [0, 4), test places
// [4, test_end), one expert per block of places.
struct CorridorConfig {
  std::string protocol;
  int seed = 0;
  std::filesystem::path root = std::filesystem::path(NEUROSHARD_SHARED_DATA) / "corridor";  // holds ref/ and query/
  int test_end = 12;
  int block_size = 4;
  int excitatory = 80;
  int epochs = 5;
  int assignment_epochs = 2;
  std::optional<int> initial_rest_ms{};  // the protocol's default when not given
  std::vector<int> theta_h_grid{0, 2, 4};

  // The configuration file's text (TOML). Tests edit it by replacing its lines, so its layout is
  // part of what they rely on: seed on line 2, one setting per line.
  std::string text() const {
    std::ostringstream toml;
    toml << "protocol = \"" << protocol << "\"\n"
         << "seed = " << seed << "\n"
         << "[data]\n"
         << "root = \"" << root.string() << "\"\n"
         << R"(reference = { folder = "ref", pattern = "*.jpg" })" << "\n"
         << R"(query = { folder = "query", pattern = "*.jpg" })" << "\n"
         << "[places]\n"
         << "calibration = [0, 4]\n"
         << "test = [4, " << test_end << "]\n"
         << "block_size = " << block_size << "\n"
         << "[ground_truth]\n"
         << "tolerance = 1\n"
         << "[network]\n"
         << "excitatory = " << excitatory << "\n"
         << "[training]\n"
         << "epochs = " << epochs << "\n"
         << "assignment_epochs = " << assignment_epochs << "\n";
    if (initial_rest_ms) toml << "initial_rest_ms = " << *initial_rest_ms << "\n";
    toml << "[regularisation]\n"
         << "theta_h_grid = [";
    for (std::size_t i = 0; i < theta_h_grid.size(); ++i) toml << (i > 0 ? ", " : "") << theta_h_grid[i];
    toml << "]\n"
         << "[evaluation]\n"
         << "sequence_lengths = [2]\n";
    return toml.str();
  }
};

// A results file (results.json, results_fixed.json) without what differs between two runs of
// the same protocol: the stage times, and the checksum that covers them too.
inline nlohmann::json results_without_timings(const std::filesystem::path& results_file) {
  nlohmann::json document = nlohmann::json::parse(read_text(results_file));
  for (nlohmann::json& entry : document.at("results")) entry.erase("stage_seconds");
  document.erase("checksum");
  return document;
}

}  // namespace neuroshard::testing
