// The program run as several processes (mpirun): a small corridor protocol run by 2, 3 and 8 ranks
// ends with the results of a single process, number for number and prediction for prediction
// (the protocol's weak experts leave many tied scores, so tie-breaking across ranks is covered),
// experts written by one number of ranks are resumed by another, and a failure on one rank ends
// every rank with one line saying which rank failed. Test Reference makes the single-process run
// the others compare with (a ctest fixture).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "program.hpp"

namespace neuroshard::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kWork = NEUROSHARD_MPI_WORK;
const fs::path kReference = kWork / "reference";
constexpr int kExperts = 9;  // 2 calibration experts, 7 test experts (corridor-small.toml)

std::vector<std::string> stage_arguments(const std::string& stage, const fs::path& out) {
  return {"vpr", stage, "--config", NEUROSHARD_MPI_CONFIG, "--data-root", NEUROSHARD_SHARED_DATA, "--out", out.string(),
          "--threads", "1", "--no-progress"};
}

Finished run_single(const std::string& stage, const fs::path& out) {
  return run_program(stage_arguments(stage, out), out.string() + "-logs-" + stage);
}

// `neuroshard vpr <stage>` started by the MPI launcher as `ranks` processes.
Finished run_ranks(int ranks, const std::string& stage, const fs::path& out) {
  // The CI runs as root in a container with fewer cores than ranks.
  std::vector<std::string> args{"--allow-run-as-root", "--oversubscribe", "-np", std::to_string(ranks),
                                "-x", "OMPI_MCA_btl_vader_single_copy_mechanism=none", kProgram.string()};
  for (const std::string& a : stage_arguments(stage, out)) args.push_back(a);
  return Program(NEUROSHARD_MPIEXEC, args, fmt::format("{}-logs-{}-{}", out.string(), stage, ranks))
      .wait(std::chrono::seconds(200));
}

fs::path expert_file(const fs::path& out, int block) { return out / "experts" / fmt::format("expert-{:04d}.nsx", block); }

// Everything a run leaves that does not depend on time must equal the reference's.
void expect_same_as_reference(const fs::path& out) {
  ASSERT_TRUE(fs::exists(out / "results.json"));
  EXPECT_EQ(results_without_timings(out / "results.json"), results_without_timings(kReference / "results.json"));
  EXPECT_EQ(read_text(out / "predictions.csv"), read_text(kReference / "predictions.csv"));
  EXPECT_EQ(json::parse(read_text(out / "diagnostics.json")), json::parse(read_text(kReference / "diagnostics.json")));
  EXPECT_EQ(json::parse(read_text(out / "calibration.json")), json::parse(read_text(kReference / "calibration.json")));
  for (int block = 0; block < kExperts; ++block)
    EXPECT_EQ(read_text(expert_file(out, block)), read_text(expert_file(kReference, block))) << "expert " << block;
  for (const auto& entry : fs::directory_iterator(kReference / "counts"))
    EXPECT_EQ(read_text(out / "counts" / entry.path().filename()), read_text(entry.path())) << entry.path().filename();
  // The similarity matrices, gathered from every rank's columns, byte for byte.
  std::size_t matrices = 0;
  for (const auto& entry : fs::directory_iterator(kReference / "similarity")) {
    ++matrices;
    EXPECT_EQ(read_text(out / "similarity" / entry.path().filename()), read_text(entry.path())) << entry.path().filename();
  }
  EXPECT_GT(matrices, 0u);
  EXPECT_EQ(read_text(out / "ground_truth.npy"), read_text(kReference / "ground_truth.npy"));
}

fs::path fresh(const std::string& name) {
  const fs::path out = kWork / name;
  fs::remove_all(out);
  return out;
}

// A copy of the reference's experts in a new output folder, without the listed ones.
fs::path with_reference_experts(const std::string& name, const std::vector<int>& removed) {
  const fs::path out = fresh(name);
  fs::create_directories(out);
  fs::copy(kReference / "experts", out / "experts");
  for (int block : removed) fs::remove(expert_file(out, block));
  return out;
}

TEST(Mpi, Reference) {
  fs::remove_all(kReference);
  fs::create_directories(kWork);
  const Finished single = run_single("run", kReference);
  ASSERT_EQ(single.exit_code, 0) << single.err;
  // The comparison is only worth something when scores tie: check the protocol still makes ties.
  std::size_t ties = 0;
  const json numbers = results_without_timings(kReference / "results.json");
  for (const json& entry : numbers.at("results")) ties += entry.at("ties").get<std::size_t>();
  EXPECT_GT(ties, 0u);
}

TEST(Mpi, TwoRanksGiveTheResultsOfOne) {
  const fs::path out = fresh("two-ranks");
  const Finished two = run_ranks(2, "run", out);
  ASSERT_EQ(two.exit_code, 0) << two.err;
  expect_same_as_reference(out);
  // Rank 0 alone prints the table (once) and logs information.
  const auto table = two.out.find("theta_h = ");
  ASSERT_NE(table, std::string::npos) << two.out;
  EXPECT_EQ(two.out.find("theta_h = ", table + 1), std::string::npos) << two.out;
  EXPECT_EQ(two.err.find("info rank 1:"), std::string::npos) << two.err;
  EXPECT_NE(two.err.find("info rank 0:"), std::string::npos) << two.err;
}

TEST(Mpi, ThreeRanksStageByStageGiveTheResultsOfOne) {
  // Three ranks: one of them holds no calibration expert.
  const fs::path out = fresh("three-ranks");
  for (const char* stage : {"train", "record", "calibrate", "evaluate"}) {
    const Finished three = run_ranks(3, stage, out);
    ASSERT_EQ(three.exit_code, 0) << stage << ": " << three.err;
  }
  expect_same_as_reference(out);
}

TEST(Mpi, EightRanksGiveTheResultsOfOne) {
  // More ranks than calibration experts, one test expert a rank (the single-place one alone):
  // the windows of sequence matching (L = 12) reach over two ranks.
  const fs::path out = fresh("eight-ranks");
  const Finished eight = run_ranks(8, "run", out);
  ASSERT_EQ(eight.exit_code, 0) << eight.err;
  expect_same_as_reference(out);
}

TEST(Mpi, ExpertsOfTwoRanksResumeInOne) {
  const fs::path out = fresh("two-then-one");
  const Finished trained = run_ranks(2, "train", out);
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  // A lost expert of each rank (1 is rank 1's calibration expert, 8 its last test expert).
  fs::remove(expert_file(out, 1));
  fs::remove(expert_file(out, 8));
  const Finished resumed = run_single("run", out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(fmt::format("train: {} experts, {} already trained", kExperts, kExperts - 2)),
            std::string::npos)
      << resumed.err;
  expect_same_as_reference(out);
}

TEST(Mpi, ExpertsOfOneProcessResumeInTwoRanks) {
  const fs::path out = with_reference_experts("one-then-two", {0, 4, 7});
  const Finished resumed = run_ranks(2, "run", out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(fmt::format("train: {} experts, {} already trained", kExperts, kExperts - 3)),
            std::string::npos)
      << resumed.err;
  expect_same_as_reference(out);
}

TEST(Mpi, AFailureOnOneRankEndsEveryRank) {
  // Expert 8 is rank 1's (the last of its run of test experts); its file is not an expert.
  const fs::path out = with_reference_experts("failure", {});
  std::ofstream(expert_file(out, 8), std::ios::binary | std::ios::trunc) << "not an expert";
  const auto start = std::chrono::steady_clock::now();
  const Finished failed = run_ranks(2, "run", out);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60)) << "a rank waited for the failed one";
  EXPECT_NE(failed.exit_code, 0) << failed.err;
  EXPECT_EQ(failed.signal, 0);
  const std::string line = "neuroshard: error: rank 1 of 2: ";
  const auto at = failed.err.find(line);
  ASSERT_NE(at, std::string::npos) << failed.err;
  const std::string message = failed.err.substr(at, failed.err.find('\n', at) - at);
  EXPECT_NE(message.find(expert_file(out, 8).string()), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out / "results.json"));
}

}  // namespace
}  // namespace neuroshard::testing
