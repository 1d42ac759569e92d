// compare_counts on counts small enough to work out by hand: Pearson's r where it is defined,
// and empty figures where it is not (a side whose counts are all equal, a silent model), so that
// two silent models never score perfect fidelity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neuroshard/core/error.hpp"
#include "neuroshard/hw/fidelity.hpp"

using namespace neuroshard;
using namespace neuroshard::hw;

namespace {

using Counts = std::vector<std::vector<std::uint32_t>>;

TEST(CountComparison, PearsonOnAKnownPair) {
  // x = (1, 2, 3), y = (1, 3, 2): centred (-1, 0, 1) and (-1, 1, 0), r = 1 / sqrt(2 * 2) = 0.5.
  const auto c = compare_counts("a", Counts{{1, 2, 3}}, "b", Counts{{1, 3, 2}});
  ASSERT_TRUE(c.correlation);
  EXPECT_NEAR(*c.correlation, 0.5, 1e-12);
  ASSERT_TRUE(c.mean_presentation_correlation);
  EXPECT_NEAR(*c.mean_presentation_correlation, 0.5, 1e-12);
  EXPECT_EQ(c.uncorrelated_presentations, 0u);
  EXPECT_EQ(c.silent_presentations, 0u);
  ASSERT_TRUE(c.winner_agreement);
  EXPECT_EQ(*c.winner_agreement, 0.0);  // neuron 2 against neuron 1
  EXPECT_EQ(c.reference_spikes, 6u);
  EXPECT_EQ(c.candidate_spikes, 6u);
  EXPECT_FALSE(c.score_correlation);  // no labels
  EXPECT_FALSE(c.best_label_agreement);
}

TEST(CountComparison, TwoSilentModelsHaveNoFidelityFigure) {
  const Counts silent{{0, 0, 0, 0}, {0, 0, 0, 0}};
  const std::vector<std::int32_t> labels{0, 0, 1, 1};
  const auto c = compare_counts("a", silent, "b", silent, labels);
  EXPECT_FALSE(c.correlation);
  EXPECT_FALSE(c.mean_presentation_correlation);
  EXPECT_EQ(c.uncorrelated_presentations, 2u);
  EXPECT_EQ(c.silent_presentations, 2u);
  EXPECT_FALSE(c.winner_agreement);
  EXPECT_FALSE(c.score_correlation);
  EXPECT_FALSE(c.best_label_agreement);
  EXPECT_EQ(c.reference_spikes, 0u);

  const nlohmann::json j = c.to_json();
  EXPECT_TRUE(j.at("correlation").is_null());
  EXPECT_TRUE(j.at("mean_presentation_correlation").is_null());
  EXPECT_TRUE(j.at("winner_agreement").is_null());
  EXPECT_TRUE(j.at("score_correlation").is_null());
  EXPECT_TRUE(j.at("best_label_agreement").is_null());
  EXPECT_EQ(j.at("silent_presentations"), 2);
}

TEST(CountComparison, OneSilentSideIsNoCorrelationAndNoAgreement) {
  const auto c = compare_counts("a", Counts{{0, 0, 0}}, "b", Counts{{0, 4, 1}});
  EXPECT_FALSE(c.correlation);  // the silent side's counts are constant
  EXPECT_EQ(c.uncorrelated_presentations, 1u);
  EXPECT_EQ(c.silent_presentations, 0u);
  ASSERT_TRUE(c.winner_agreement);  // one side answered, the other did not: a disagreement
  EXPECT_EQ(*c.winner_agreement, 0.0);
}

TEST(CountComparison, EqualNonZeroCountsHaveAWinnerButNoCorrelation) {
  const auto c = compare_counts("a", Counts{{3, 3, 3}}, "b", Counts{{3, 3, 3}});
  EXPECT_FALSE(c.correlation);
  EXPECT_EQ(c.silent_presentations, 0u);
  ASSERT_TRUE(c.winner_agreement);  // a tie goes to the lowest index on both sides
  EXPECT_EQ(*c.winner_agreement, 1.0);
}

TEST(CountComparison, SilentPresentationsAreLeftOutOfTheMeansAndCounted) {
  // Presentation 0: both silent. Presentation 1: identical, r = 1. Presentation 2: reversed, r = -1.
  const Counts a{{0, 0, 0}, {1, 2, 5}, {1, 2, 3}};
  const Counts b{{0, 0, 0}, {1, 2, 5}, {3, 2, 1}};
  const std::vector<std::int32_t> labels{0, 1, 1};
  const auto c = compare_counts("a", a, "b", b, labels);
  EXPECT_EQ(c.presentations, 3u);
  EXPECT_EQ(c.silent_presentations, 1u);
  EXPECT_EQ(c.uncorrelated_presentations, 1u);
  ASSERT_TRUE(c.mean_presentation_correlation);
  EXPECT_NEAR(*c.mean_presentation_correlation, 0.0, 1e-12);  // (1 + -1) / 2, not / 3
  ASSERT_TRUE(c.winner_agreement);
  EXPECT_EQ(*c.winner_agreement, 0.5);  // agree on 1 of the 2 presentations with spikes
  ASSERT_TRUE(c.correlation);  // over every count, the silent presentation's zeros included
  ASSERT_TRUE(c.score_correlation);
  ASSERT_TRUE(c.best_label_agreement);
  // Label scores: presentation 1 (1, 3.5) and (1, 3.5); presentation 2 (1, 2.5) and (3, 1.5).
  EXPECT_EQ(*c.best_label_agreement, 0.5);
}

// The line of the table that starts with `effect`.
std::string row(const std::string& table, const std::string& effect) {
  for (std::size_t at = 0; at < table.size();) {
    const std::size_t end = table.find('\n', at);
    const std::string line = table.substr(at, end - at);
    if (line.starts_with(effect)) return line;
    at = end == std::string::npos ? table.size() : end + 1;
  }
  return {};
}

TEST(CountComparison, TableSaysWhatIsUndefined) {
  const Counts silent{{0, 0}};
  const Counts some{{2, 1}};
  const std::vector<std::int32_t> labels{0, 1};
  FidelityReport r;
  r.presentations = 1;
  r.mapping = compare_counts("float_conductance", silent, "float_current", silent, labels);
  r.quantisation = compare_counts("float_current", some, "fixed_current", some, labels);
  r.end_to_end = r.noise_floor = r.current_noise_floor = r.quantisation;
  const std::string table = r.to_table();
  const std::string mapping = row(table, "mapping"), quantisation = row(table, "quantisation");
  EXPECT_NE(mapping.find("n/a"), std::string::npos) << table;
  EXPECT_EQ(quantisation.find("n/a"), std::string::npos) << table;
  EXPECT_NE(quantisation.find("1.0000"), std::string::npos) << table;
  EXPECT_NE(table.find("1 silent on both sides"), std::string::npos) << table;
  EXPECT_EQ(table.find("nan"), std::string::npos) << table;
}

TEST(CountComparison, RefusesMismatchedRuns) {
  EXPECT_THROW(compare_counts("a", Counts{{1}}, "b", Counts{}), Error);
  EXPECT_THROW(compare_counts("a", Counts{{1, 2}}, "b", Counts{{1}}), Error);
  const std::vector<std::int32_t> labels{0};
  EXPECT_THROW(compare_counts("a", Counts{{1, 2}}, "b", Counts{{1, 2}}, labels), Error);
}

}  // namespace
