#pragma once
// Where the NIR peer files are: NIR's own sample graphs, reference graph and simulation
// (../shared/peers/nir, NEUROSHARD_NIR_PEERS) and the fixtures made from them (fixtures/nir).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace neuroshard::test_support {

inline std::filesystem::path nir_peers() { return NEUROSHARD_NIR_PEERS; }
inline std::filesystem::path nir_fixtures() { return std::filesystem::path(NEUROSHARD_FIXTURES) / "nir"; }

inline nlohmann::json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  return nlohmann::json::parse(in);
}

}  // namespace neuroshard::test_support

// The peer folder is shared data beside the project; without it the tests that need it skip.
#define NEUROSHARD_REQUIRE_NIR_PEERS()                                                        \
  do {                                                                                         \
    if (!std::filesystem::is_directory(::neuroshard::test_support::nir_peers()))               \
      GTEST_SKIP() << "no NIR peer folder at " << ::neuroshard::test_support::nir_peers();     \
  } while (0)
