// Place recognition on real data under test (ctest label "slow"): whole protocol runs of the
// neuroshard program, the faithful reference method and the recommended one, on corridor, the
// embedded nordland-mini and nordland-3season. Each checks the single-query P@100R of the
// regularised ensemble against a band around its documented figure (docs/results.md, "Accuracy
// under test"), and the SAD baseline against its exact, deterministic figure.
//
// How the bands were made: every run below was made with seeds 0, 1 and 2 (scripts/accuracy-seeds.sh
// repeats them); a band runs from the lowest of the three figures minus 5 points to the highest plus
// 5 points (clamped to [0, 100]). An ensemble that answers at random (1 in 25 to 1 in 111) falls
// below every lower bound.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "program.hpp"

namespace neuroshard::testing {
namespace {

namespace fs = std::filesystem;

// Bands of the regularised ensemble's single-query P@100R, % (low, high). Seeds 0 / 1 / 2 gave:
//   corridor faithful 22.1 / 25.6 / 16.3, recommended 32.6 / 41.9 / 38.4;
//   nordland-mini faithful 34.7 / 30.7 / 36.0, recommended 78.7 / 76.7 / 78.0;
//   nordland-3season faithful 14.7 / 14.7 / 22.7, recommended 72.0 / 72.0 / 72.0.
constexpr double kCorridorFaithful[2] = {11.3, 30.6};
constexpr double kCorridorRecommended[2] = {27.6, 46.9};
constexpr double kMiniFaithful[2] = {25.7, 41.0};
constexpr double kMiniRecommended[2] = {71.7, 83.7};
constexpr double kThreeSeasonFaithful[2] = {9.7, 27.7};
constexpr double kThreeSeasonRecommended[2] = {67.0, 77.0};

const fs::path kSource = NEUROSHARD_SOURCE_DIR;
const fs::path kWork = NEUROSHARD_ACCURACY_WORK;

// The results.json entries of one whole run (trained from scratch into its own folder).
nlohmann::json run_protocol(const std::string& config, const std::string& name, bool shared_data) {
  const fs::path out = kWork / name;
  fs::remove_all(out);
  std::vector<std::string> args{"vpr", "run", "--config", (kSource / config).string(), "--out", out.string(),
                                "--threads", "2", "--no-progress"};
  if (shared_data) {
    args.push_back("--data-root");
    args.push_back(NEUROSHARD_SHARED_DATA);
  }
  const Finished done = run_program(args, kWork / (name + "-logs"));
  EXPECT_EQ(done.exit_code, 0) << done.err;
  return nlohmann::json::parse(read_text(out / "results.json")).at("results");
}

const nlohmann::json& entry(const nlohmann::json& results, const std::string& kind, bool regularised,
                            const std::string& input = "") {
  for (const nlohmann::json& e : results)
    if (e.at("kind") == kind && e.at("regularised") == regularised && e.at("sequence_length") == 1 &&
        (input.empty() || e.at("input") == input) && e.at("method").get<std::string>().find("[tolerance") == std::string::npos &&
        e.at("method").get<std::string>().find("[reference") == std::string::npos)
      return e;
  throw std::runtime_error("no " + kind + " entry");
}

void expect_band(const nlohmann::json& results, double low_percent, double high_percent) {
  const double p = 100.0 * entry(results, "ensemble", true).at("p_at_100r").get<double>();
  EXPECT_GE(p, low_percent) << entry(results, "ensemble", true).at("method");
  EXPECT_LE(p, high_percent) << entry(results, "ensemble", true).at("method");
}

TEST(Accuracy, CorridorFaithful) {
  const nlohmann::json results = run_protocol("configs/corridor.toml", "corridor-faithful", true);
  // SAD on the corridor test block, tolerance 2: 31 of 86 queries (36.0 %), exactly.
  EXPECT_DOUBLE_EQ(entry(results, "sad", false, "plain").at("p_at_100r").get<double>(), 31.0 / 86.0);
  expect_band(results, kCorridorFaithful[0], kCorridorFaithful[1]);
}

TEST(Accuracy, CorridorRecommended) {
  const nlohmann::json results = run_protocol("configs/recommended/corridor.toml", "corridor-recommended", true);
  EXPECT_DOUBLE_EQ(entry(results, "sad", false, "plain").at("p_at_100r").get<double>(), 31.0 / 86.0);
  expect_band(results, kCorridorRecommended[0], kCorridorRecommended[1]);
}

TEST(Accuracy, NordlandMiniFaithful) {
  expect_band(run_protocol("configs/default.toml", "mini-faithful", false), kMiniFaithful[0], kMiniFaithful[1]);
}

TEST(Accuracy, NordlandMiniRecommended) {
  expect_band(run_protocol("configs/recommended/nordland-mini.toml", "mini-recommended", false), kMiniRecommended[0],
              kMiniRecommended[1]);
}

TEST(Accuracy, NordlandThreeSeasonFaithful) {
  expect_band(run_protocol("configs/nordland-3season.toml", "3season-faithful", true), kThreeSeasonFaithful[0],
              kThreeSeasonFaithful[1]);
}

TEST(Accuracy, NordlandThreeSeasonRecommended) {
  expect_band(run_protocol("configs/recommended/nordland-3season.toml", "3season-recommended", true),
              kThreeSeasonRecommended[0], kThreeSeasonRecommended[1]);
}

}  // namespace
}  // namespace neuroshard::testing
