// Method names for tables: at most 40 characters, the abbreviations and keys spelled out in the
// legend, and names left alone when every one fits.
#include "neuroshard/ensemble/method_names.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace neuroshard::ensemble {
namespace {

const std::string kVariants =
    "calibrated input gain, on-off inputs, standardised weights, uniform theta 25 mV, first-spike fusion, theta_h per "
    "recorded place, mean-drive answers";

bool in_legend(const ShortNames& names, const std::string& line) {
  return std::find(names.legend.begin(), names.legend.end(), line) != names.legend.end();
}

TEST(ShortMethodNames, NamesThatFitAreKeptWithoutLegend) {
  const std::vector<std::string> full{"sad", "sad + sequence L=10", "ensemble-snn (regularised)"};
  const ShortNames names = short_method_names(full);
  EXPECT_EQ(names.names, full);
  EXPECT_TRUE(names.legend.empty());
  EXPECT_EQ(legend_text(names), "");
}

TEST(ShortMethodNames, LongNamesAreAbbreviatedAndKeyedWithinTheWidth) {
  const std::vector<std::string> full{
      "sad",
      "sad (calibrated input gain) [best of 2 reference traverses] + sequence L=10 [tolerance 1]",
      "ensemble-snn (hyperactive kept, " + kVariants + ")",
      "ensemble-snn (regularised, " + kVariants + ") + sequence L=10",
      "ensemble templates (learned weights, no spikes) [tolerance 1]",
      "sad [reference nordland-3season/summer] + sequence L=10 [tolerance 1]"};
  const ShortNames names = short_method_names(full);
  for (const std::string& name : names.names) EXPECT_LE(name.size(), kTableNameWidth) << name;
  EXPECT_EQ(names.names[0], "sad");
  EXPECT_EQ(names.names[1], "sad (gain) [best of 2] +seq L=10 [tol 1]");
  EXPECT_EQ(names.names[2], "ensemble-snn (kept +A)");
  EXPECT_EQ(names.names[3], "ensemble-snn (reg +A) +seq L=10");
  EXPECT_EQ(names.names[4], "templates [tol 1]");
  EXPECT_EQ(names.names[5], "sad [ref 1] +seq L=10 [tol 1]");
  EXPECT_TRUE(in_legend(names, "A = gain, on-off inputs, standardised weights, uniform theta 25 mV, first-spike fusion, "
                               "theta_h per recorded place, mean-drive answers"));
  EXPECT_TRUE(in_legend(names, "ref 1 = reference nordland-3season/summer"));
  EXPECT_TRUE(in_legend(names, "gain = calibrated input gain"));
  EXPECT_TRUE(in_legend(names, "templates = ensemble templates (learned weights, no spikes)"));
  EXPECT_EQ(legend_text(names).rfind("where:\n  ", 0), 0u);
}

TEST(ShortMethodNames, ANameStillTooLongIsCutWithAKeyToItsFullName) {
  const std::string very_long = "an-unknown-method-with-a-name-of-many-many-characters-and-no-list";
  const ShortNames names = short_method_names(std::vector<std::string>{very_long, "sad"});
  EXPECT_EQ(names.names[0].size(), kTableNameWidth);
  EXPECT_EQ(names.names[0].substr(names.names[0].size() - 2), "~1");
  EXPECT_TRUE(in_legend(names, "~1 = " + very_long));
  EXPECT_EQ(names.names[1], "sad");
}

}  // namespace
}  // namespace neuroshard::ensemble
