#pragma once
// The places of a place-recognition protocol as benchmarks use them: the protocol file read, its
// traverses opened, filtered and aligned exactly as the vpr pipeline does, and every place of the
// first reference traverse and of the query traverse pre-processed into the images the experts see.
#include <neuroshard/ensemble/protocol_config.hpp>
#include <neuroshard/ensemble/traverse.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace neuroshard::bench {

struct ProtocolPlaces {
  ensemble::ProtocolConfig config;
  std::vector<std::string> names;                // file name of every place, in place order
  std::vector<ensemble::PlaceImage> references;  // the first reference traverse
  std::vector<ensemble::PlaceImage> queries;

  // Experts are numbered calibration blocks first, then test blocks (as the pipeline saves them).
  std::size_t calibration_block_count() const {
    return ensemble::place_blocks(config.calibration.first, config.calibration.last, config.block_size).size();
  }
  std::vector<ensemble::PlaceBlock> test_blocks() const {
    return ensemble::place_blocks(config.test.first, config.test.last, config.block_size);
  }
};

inline ensemble::Traverse open_protocol_traverse(const ensemble::TraverseSpec& spec, const std::filesystem::path& root) {
  if (!spec.list.empty()) return ensemble::traverse_from_list(spec.list.is_absolute() ? spec.list : root / spec.list);
  return ensemble::traverse_from_folder(spec.folder.is_absolute() ? spec.folder : root / spec.folder, spec.pattern);
}

inline ProtocolPlaces load_protocol_places(const std::filesystem::path& protocol_file, unsigned threads) {
  ProtocolPlaces places;
  places.config = ensemble::load_protocol_config(protocol_file);
  const ensemble::ProtocolConfig& c = places.config;
  std::vector<ensemble::Traverse> traverses{open_protocol_traverse(c.references.front(), c.data_root),
                                            open_protocol_traverse(c.query, c.data_root)};
  if (c.frame_filter) {
    const auto filter = c.frame_filter->is_absolute() ? *c.frame_filter : c.data_root / *c.frame_filter;
    for (auto& t : traverses) t = ensemble::apply_frame_filter(t, filter);
  }
  traverses = ensemble::common_places(traverses);
  const std::size_t needed = std::max(c.calibration.last, c.test.last);
  if (traverses.front().size() < needed)
    throw ensemble::DataError(fmt::format("{}: places end at {} but the data under {} holds {} common places",
                                          protocol_file.string(), needed, c.data_root.string(),
                                          traverses.front().size()));
  for (auto& t : traverses) t.files.resize(needed);
  for (const auto& file : traverses.front().files) places.names.push_back(file.filename().string());
  places.references = ensemble::load_images(traverses[0], {}, threads);
  places.queries = ensemble::load_images(traverses[1], {}, threads);
  return places;
}

}  // namespace neuroshard::bench
