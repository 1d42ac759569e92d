#pragma once
// Method names short enough for a table column, with the legend that spells them out. The full
// names (results.json) list every variant a method uses and run to 200 characters; a table shows
//   - the common phrases abbreviated: "+ sequence L=10" as "+seq L=10", "[tolerance 0]" as
//     "[tol 0]", "calibrated input gain" as "gain", "hyperactive kept" as "kept", ...;
//   - where still too long, a parenthesised list cut to its first item and a key for the rest
//     ("(reg +A)", A = "on-off inputs, standardised weights, ..."), and a reference
//     traverse's name as a key ("[ref 1]");
//   - where still too long, the name cut with a numbered key ("...~1") that the legend spells out.
// The legend holds one line for every key and every abbreviation used, and nothing when no name
// was shortened.
#include <span>
#include <string>
#include <vector>

namespace neuroshard::ensemble {

inline constexpr std::size_t kTableNameWidth = 40;

struct ShortNames {
  std::vector<std::string> names;   // one per full name, in order; at most `width` characters
  std::vector<std::string> legend;  // lines such as "A = on-off inputs, standardised weights"
};

ShortNames short_method_names(std::span<const std::string> full_names, std::size_t width = kTableNameWidth);

// The legend as text: "where:" and an indented line per entry, or "" for none.
std::string legend_text(const ShortNames& names);

}  // namespace neuroshard::ensemble
