#include "neuroshard/ensemble/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {
namespace {

[[noreturn]] void fail_io(const std::filesystem::path& path, std::string_view step, int error_number) {
  throw Error(fmt::format("cannot write '{}': {} failed: {}", path.string(), step, std::strerror(error_number)));
}

// Makes the rename itself durable: until the folder's entry reaches the disk, a power cut could
// bring back the old file (never a partial one: the content was flushed before the rename).
void sync_folder_of(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  const int descriptor = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (descriptor < 0) return;  // a folder that cannot be opened for reading cannot be synced either
  const int result = ::fsync(descriptor);
  const int error_number = errno;
  ::close(descriptor);
  if (result != 0 && error_number != EINVAL) fail_io(folder, "fsync of the folder", error_number);
}

// Owns the descriptor of the temporary file; removes the file unless the write was committed.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::filesystem::path path) : path_(std::move(path)) {
    descriptor_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (descriptor_ < 0) fail_io(path_, "open", errno);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (descriptor_ >= 0) ::close(descriptor_);
    if (!committed_) {
      std::error_code ignored;
      std::filesystem::remove(path_, ignored);
    }
  }

  void write(const char* data, std::size_t size) {
    while (size > 0) {
      const ::ssize_t written = ::write(descriptor_, data, size);
      if (written < 0) {
        if (errno == EINTR) continue;
        fail_io(path_, "write", errno);
      }
      data += written;
      size -= static_cast<std::size_t>(written);
    }
  }

  // Flushes the bytes to the device, closes, and renames over `target`.
  void commit_as(const std::filesystem::path& target) {
    if (::fsync(descriptor_) != 0) fail_io(path_, "fsync", errno);
    const int descriptor = descriptor_;
    descriptor_ = -1;
    if (::close(descriptor) != 0) fail_io(path_, "close", errno);
    std::error_code error;
    std::filesystem::rename(path_, target, error);
    if (error) {
      throw Error(fmt::format("cannot write '{}': renaming '{}' failed: {}", target.string(), path_.string(),
                              error.message()));
    }
    committed_ = true;
    sync_folder_of(target);
  }

 private:
  std::filesystem::path path_;
  int descriptor_ = -1;
  bool committed_ = false;
};

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  return temporary;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  if (path.empty() || !path.has_filename()) throw Error(fmt::format("cannot write '{}': not a file name", path.string()));
  TemporaryFile file(temporary_path_for(path));
  file.write(bytes.data(), bytes.size());
  file.commit_as(path);
}

void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace neuroshard::ensemble
