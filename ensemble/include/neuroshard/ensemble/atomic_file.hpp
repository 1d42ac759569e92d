#pragma once
// Writing a file so that readers only ever see the old content or the complete new content:
// the bytes go to "<path>.tmp" in the same folder, are flushed to disk, and the temporary file
// is then renamed over the target (a rename within one file system is atomic on POSIX).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace neuroshard::ensemble {

// Replaces `path` by `bytes`. The folder must exist. Throws neuroshard::Error naming the path and
// the failing step; on failure the target is untouched and the temporary file is removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);
void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

// The temporary file used by write_file_atomically for `path` ("<path>.tmp").
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

}  // namespace neuroshard::ensemble
