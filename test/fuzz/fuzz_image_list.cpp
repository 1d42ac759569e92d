// Fuzz target: any bytes given as an image list (or a frame list) must give a traverse or be
// refused with a DataError; never a crash or another exception. The list sits in a folder that
// holds a few files, so that some lines name files that exist.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/removed_path.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/traverse.hpp"

namespace {

const std::filesystem::path& scratch_folder() {
  static const neuroshard::test_support::RemovedPath folder{[] {
    const auto path = std::filesystem::temp_directory_path() / ("neuroshard-fuzz-list-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path / "images");
    for (const char* name : {"a.jpg", "b.jpg", "images/0001.png", "images/0002.png"}) std::ofstream(path / name) << "x";
    return path;
  }()};
  return folder.path();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path list = scratch_folder() / "list.txt";
  {
    std::ofstream out(list, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  namespace ens = neuroshard::ensemble;
  try {
    const ens::Traverse traverse = ens::traverse_from_list(list);
    if (traverse.empty()) __builtin_trap();  // documented: a list naming no image is refused
  } catch (const ens::DataError&) {
  }
  try {
    ens::read_name_list(list);
  } catch (const ens::DataError&) {
  }
  return 0;
}
