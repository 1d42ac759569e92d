#include "neuroshard/ensemble/traverse.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/simulator.hpp"
#include "neuroshard/ensemble/data_error.hpp"

namespace neuroshard::ensemble {

namespace fs = std::filesystem;

bool matches_pattern(std::string_view name, std::string_view pattern) {
  // Greedy matching with one backtrack point: the most recent '*' absorbs one more character
  // whenever the rest fails to match.
  std::size_t n = 0, p = 0;
  std::size_t star = std::string_view::npos, star_n = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++n;
      ++p;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      star_n = n;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      n = ++star_n;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

namespace {

bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// The runs of digits of a name, without their leading zeros.
std::vector<std::string_view> numbers_in(std::string_view name) {
  std::vector<std::string_view> numbers;
  for (std::size_t i = 0; i < name.size();) {
    if (!is_digit(name[i])) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < name.size() && is_digit(name[end])) ++end;
    std::size_t start = i;
    while (start + 1 < end && name[start] == '0') ++start;
    numbers.push_back(name.substr(start, end - start));
    i = end;
  }
  return numbers;
}

// Compares two digit strings without leading zeros by value, however long they are.
bool number_less(std::string_view a, std::string_view b) {
  return a.size() != b.size() ? a.size() < b.size() : a < b;
}

std::string trimmed(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = line.find_last_not_of(" \t\r\n");
  return line.substr(first, last - first + 1);
}

// The meaningful lines of a list file with their 1-based line numbers.
std::vector<std::pair<std::size_t, std::string>> read_list_lines(const fs::path& list_file,
                                                                  std::string_view what) {
  std::error_code error;
  if (!fs::exists(list_file, error)) fail_data("{} {} does not exist", what, list_file.string());
  if (fs::is_directory(list_file, error)) fail_data("{} {} is a folder, expected a text file", what, list_file.string());
  std::ifstream in(list_file);
  if (!in) fail_data("{} {} cannot be opened for reading", what, list_file.string());
  std::vector<std::pair<std::size_t, std::string>> lines;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::string entry = trimmed(line);
    if (!entry.empty() && entry.front() != '#') lines.emplace_back(number, std::move(entry));
  }
  return lines;
}

std::string file_name(const fs::path& file) { return file.filename().string(); }

void sort_in_place_order(std::vector<fs::path>& files) {
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return place_order_less(file_name(a), file_name(b)); });
}

// "data/summer" and "data/summer/" are both the folder "summer".
std::string folder_name(const fs::path& folder) {
  const fs::path normal = folder.lexically_normal();
  return normal.has_filename() ? normal.filename().string() : normal.parent_path().filename().string();
}

std::string describe(const Traverse& traverse) {
  return fmt::format("traverse '{}' ({})", traverse.name, traverse.source.string());
}

}  // namespace

bool place_order_less(std::string_view a, std::string_view b) {
  const std::vector<std::string_view> numbers_a = numbers_in(a), numbers_b = numbers_in(b);
  if (numbers_a != numbers_b) {
    return std::lexicographical_compare(numbers_a.begin(), numbers_a.end(), numbers_b.begin(), numbers_b.end(),
                                        number_less);
  }
  return a < b;
}

Traverse traverse_from_folder(const fs::path& folder, std::string_view pattern, std::string name) {
  std::error_code error;
  if (!fs::exists(folder, error)) fail_data("image folder {} does not exist", folder.string());
  if (!fs::is_directory(folder, error)) fail_data("{} is not a folder, expected a folder of images", folder.string());
  Traverse traverse;
  traverse.name = name.empty() ? folder_name(folder) : std::move(name);
  traverse.source = folder;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && matches_pattern(file_name(entry.path()), pattern)) {
      traverse.files.push_back(entry.path());
    }
  }
  if (traverse.files.empty()) fail_data("image folder {} holds no file matching '{}'", folder.string(), pattern);
  sort_in_place_order(traverse.files);
  return traverse;
}

Traverse traverse_from_list(const fs::path& list_file, std::string name) {
  Traverse traverse;
  traverse.name = name.empty() ? list_file.stem().string() : std::move(name);
  traverse.source = list_file;
  const fs::path base = list_file.parent_path();
  for (const auto& [line, entry] : read_list_lines(list_file, "image list")) {
    const fs::path listed(entry);
    fs::path file = listed.is_absolute() ? listed : base / listed;
    std::error_code error;
    if (!fs::exists(file, error)) {
      fail_data("image list {}, line {}: image {} does not exist", list_file.string(), line, file.string());
    }
    if (!fs::is_regular_file(file, error)) {
      fail_data("image list {}, line {}: image {} is not a regular file, expected an image file", list_file.string(),
                line, file.string());
    }
    traverse.files.push_back(std::move(file));
  }
  if (traverse.files.empty()) fail_data("image list {} names no image", list_file.string());
  return traverse;
}

std::vector<std::string> read_name_list(const fs::path& list_file) {
  std::vector<std::string> names;
  for (auto& [line, entry] : read_list_lines(list_file, "frame list")) names.push_back(std::move(entry));
  return names;
}

Traverse apply_frame_filter(const Traverse& traverse, const fs::path& filter_file) {
  const std::vector<std::string> listed = read_name_list(filter_file);
  const std::unordered_set<std::string> kept(listed.begin(), listed.end());
  Traverse filtered{traverse.name, traverse.source, {}};
  std::copy_if(traverse.files.begin(), traverse.files.end(), std::back_inserter(filtered.files),
               [&](const fs::path& file) { return kept.contains(file_name(file)); });
  if (filtered.files.empty()) {
    fail_data("no frame of {} is listed in frame filter {}", describe(traverse), filter_file.string());
  }
  sort_in_place_order(filtered.files);
  return filtered;
}

std::vector<Traverse> common_places(const std::vector<Traverse>& traverses) {
  if (traverses.empty()) return {};
  // For each traverse, its files by name.
  std::vector<std::unordered_map<std::string, const fs::path*>> by_name(traverses.size());
  for (std::size_t t = 0; t < traverses.size(); ++t) {
    for (const fs::path& file : traverses[t].files) {
      if (!by_name[t].emplace(file_name(file), &file).second) {
        fail_data("{} holds the file name {} twice; places are matched by file name", describe(traverses[t]),
                  file_name(file));
      }
    }
  }
  std::vector<Traverse> common;
  for (const Traverse& traverse : traverses) common.push_back(Traverse{traverse.name, traverse.source, {}});
  for (const fs::path& file : traverses.front().files) {
    const std::string name = file_name(file);
    const bool everywhere =
        std::all_of(by_name.begin(), by_name.end(), [&](const auto& files) { return files.contains(name); });
    if (!everywhere) continue;
    for (std::size_t t = 0; t < traverses.size(); ++t) common[t].files.push_back(*by_name[t].at(name));
  }
  if (common.front().files.empty()) {
    std::string names;
    for (const Traverse& traverse : traverses) names += (names.empty() ? "" : ", ") + describe(traverse);
    fail_data("{} have no file name in common", names);
  }
  return common;
}

std::vector<PlaceImage> load_images(const Traverse& traverse, const PreprocessConfig& config, unsigned threads) {
  validate(config);
  std::vector<PreprocessedImage> loaded(traverse.size());
  parallel_for(traverse.size(), threads,
               [&](std::size_t i) { loaded[i] = preprocess_image_file(traverse.files[i], config); });
  std::vector<PlaceImage> images;
  images.reserve(loaded.size());
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    const SourceSize size = loaded[i].source, expected = loaded.front().source;
    if (size != expected) {
      fail_data("image {} is {}x{} pixels but {}, the first frame of {}, is {}x{}; the frames of a traverse must "
                "share one size",
                traverse.files[i].string(), size.width, size.height, traverse.files.front().string(),
                describe(traverse), expected.width, expected.height);
    }
    images.push_back(loaded[i].pixels);
  }
  return images;
}

std::vector<PlaceBlock> place_blocks(std::size_t first, std::size_t last, std::size_t block_size) {
  if (block_size == 0) fail_parameter("place block size must be > 0, got 0");
  if (first > last) fail_parameter("place range [{}, {}) is reversed", first, last);
  std::vector<PlaceBlock> blocks;
  for (std::size_t begin = first; begin < last; begin += block_size) {
    blocks.push_back(PlaceBlock{begin, std::min(last, begin + block_size)});
  }
  return blocks;
}

}  // namespace neuroshard::ensemble
