// Fuzz target: any bytes given to the model-file loaders must load or be refused with a
// ModelFileError; never a crash, a hang, a huge allocation or another exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/removed_path.hpp"
#include "neuroshard/ensemble/model_file.hpp"

namespace {

const std::filesystem::path& scratch_file() {
  static const neuroshard::test_support::RemovedPath file{
      std::filesystem::temp_directory_path() / ("neuroshard-fuzz-model-" + std::to_string(::getpid()) + ".nsx")};
  return file.path();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  namespace ens = neuroshard::ensemble;
  try {
    ens::load_expert(scratch_file(), 0);
  } catch (const ens::ModelFileError&) {
  }
  try {
    ens::load_counts(scratch_file(), 0);
  } catch (const ens::ModelFileError&) {
  }
  return 0;
}
