#pragma once
// A traverse is one pass of a camera along a route: a name and its frames in travel order. Place
// i of one traverse and place i of another are the same place once they hold the same file names
// (see common_places), which is how the Nordland seasons are aligned.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/ensemble/preprocess.hpp"

namespace neuroshard::ensemble {

struct Traverse {
  std::string name;
  std::filesystem::path source;  // the folder or list file it was built from, for messages
  std::vector<std::filesystem::path> files;

  std::size_t size() const { return files.size(); }
  bool empty() const { return files.empty(); }
};

// True when name matches a glob-style pattern: '*' stands for any run of characters, '?' for one.
bool matches_pattern(std::string_view name, std::string_view pattern);

// Orders file names by the numbers they contain (read as integers, left to right), then by name,
// so that images-9.png comes before images-10.png.
bool place_order_less(std::string_view a, std::string_view b);

// The regular files of folder whose name matches pattern, in place order. The name defaults to
// the folder's name. Throws DataError naming the folder when it is missing or nothing matches.
Traverse traverse_from_folder(const std::filesystem::path& folder, std::string_view pattern = "*",
                              std::string name = {});

// One image path per line, in the order given; relative paths are relative to the list file's
// folder; blank lines and lines starting with '#' are skipped. The name defaults to the list
// file's stem. Throws DataError naming the list (and line) when a listed file does not exist.
Traverse traverse_from_list(const std::filesystem::path& list_file, std::string name = {});

// The names listed in a text file, one per line (blanks and '#' comments skipped).
std::vector<std::string> read_name_list(const std::filesystem::path& list_file);

// Keeps the frames of traverse whose file name appears in filter_file (the reference
// implementation's vprsnn_frame_filter.txt for Nordland), in place order. Throws DataError naming
// the filter file when no frame is left.
Traverse apply_frame_filter(const Traverse& traverse, const std::filesystem::path& filter_file);

// Restricts every traverse to the file names present in all of them, in the first traverse's
// order, so that place i is the same place in each. Throws DataError when a traverse holds a file
// name twice or when no place is common to all.
std::vector<Traverse> common_places(const std::vector<Traverse>& traverses);

// Pre-processes every frame of traverse on `threads` threads (0: all cores). Throws DataError
// naming the file when a frame cannot be read or its size differs from the first frame's.
std::vector<PlaceImage> load_images(const Traverse& traverse, const PreprocessConfig& config = {},
                                    unsigned threads = 0);

// Places [first, last) of a traverse, trained as one expert's share.
struct PlaceBlock {
  std::size_t first = 0;
  std::size_t last = 0;  // one past the final place
  std::size_t size() const { return last - first; }
  friend bool operator==(const PlaceBlock&, const PlaceBlock&) = default;
};

// Consecutive blocks of block_size places covering [first, last); the final block holds the rest.
std::vector<PlaceBlock> place_blocks(std::size_t first, std::size_t last, std::size_t block_size = 25);

}  // namespace neuroshard::ensemble
