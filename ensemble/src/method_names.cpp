#include "neuroshard/ensemble/method_names.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <regex>

namespace neuroshard::ensemble {
namespace {

struct Abbreviation {
  const char* full;
  const char* shown;
  const char* legend;
};

// Phrases of the names the pipeline and the hardware comparison give, in the order applied.
constexpr Abbreviation kAbbreviations[] = {
    {"ensemble templates (learned weights, no spikes)", "templates",
     "templates = ensemble templates (learned weights, no spikes)"},
    {" + sequence L=", " +seq L=", "+seq L=n = + sequence L=n: sequence matching over the last n queries"},
    {"[tolerance ", "[tol ", "[tol n] = [tolerance n]: correct within n places"},
    {"calibrated input gain", "gain", "gain = calibrated input gain"},
    {"hyperactive kept", "kept", "kept = hyperactive kept: every neuron kept"},
    {"(regularised", "(reg", "reg = regularised: the hyperactive neurons removed"},
    {"(another input draw)", "(draw 2)", "draw 2 = another input draw (of the input spikes)"},
    {" reference traverses]", "]", "[best of n] = [best of n reference traverses]"},
};

bool replace_all(std::string& text, const std::string& from, const std::string& to) {
  bool replaced = false;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
    replaced = true;
  }
  return replaced;
}

std::string letter_key(std::size_t index) {
  std::string key;
  for (std::size_t i = index + 1; i > 0; i = (i - 1) / 26) key.insert(key.begin(), char('A' + (i - 1) % 26));
  return key;
}

}  // namespace

ShortNames short_method_names(std::span<const std::string> full_names, std::size_t width) {
  ShortNames out{{full_names.begin(), full_names.end()}, {}};
  const bool too_long = std::any_of(full_names.begin(), full_names.end(), [&](const std::string& n) { return n.size() > width; });
  if (!too_long) return out;
  // Every name abbreviated alike, so that the rows of one table read the same way.
  for (const Abbreviation& a : kAbbreviations) {
    bool used = false;
    for (std::string& name : out.names) used = replace_all(name, a.full, a.shown) || used;
    if (used) out.legend.emplace_back(a.legend);
  }
  // Then, for the names still too long: reference traverses and the rest of parenthesised lists as keys.
  std::map<std::string, std::string> references, rests;
  std::vector<std::string> reference_lines, rest_lines;
  const std::regex reference(R"(\[reference ([^\]]+)\])");
  for (std::string& name : out.names) {
    if (name.size() <= width) continue;
    std::smatch m;
    if (std::regex_search(name, m, reference)) {
      auto [at, added] = references.emplace(m[1].str(), std::to_string(references.size() + 1));
      if (added) reference_lines.push_back(fmt::format("ref {} = reference {}", at->second, at->first));
      name.replace(static_cast<std::size_t>(m.position(0)), static_cast<std::size_t>(m.length(0)),
                   fmt::format("[ref {}]", at->second));
    }
    const std::size_t open = name.find('('), close = name.find(')', open == std::string::npos ? 0 : open);
    const std::size_t comma = name.find(", ", open == std::string::npos ? 0 : open);
    if (name.size() > width && open != std::string::npos && close != std::string::npos && comma < close) {
      const std::string rest = name.substr(comma + 2, close - comma - 2);
      auto [at, added] = rests.emplace(rest, letter_key(rests.size()));
      if (added) rest_lines.push_back(fmt::format("{} = {}", at->second, rest));
      name.replace(comma, close - comma, " +" + at->second);
    }
  }
  out.legend.insert(out.legend.end(), rest_lines.begin(), rest_lines.end());
  out.legend.insert(out.legend.end(), reference_lines.begin(), reference_lines.end());
  // Last, the names still too long are cut, each with its own number.
  std::size_t cut = 0;
  for (std::size_t i = 0; i < out.names.size(); ++i) {
    std::string& name = out.names[i];
    if (name.size() <= width) continue;
    const std::string key = fmt::format("~{}", ++cut);
    name = name.substr(0, width > key.size() ? width - key.size() : 0) + key;
    out.legend.push_back(fmt::format("{} = {}", key, full_names[i]));
  }
  return out;
}

std::string legend_text(const ShortNames& names) {
  if (names.legend.empty()) return "";
  std::string text = "where:\n";
  for (const std::string& line : names.legend) text += "  " + line + "\n";
  return text;
}

}  // namespace neuroshard::ensemble
