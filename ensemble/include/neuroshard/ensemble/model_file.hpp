#pragma once
// Durable files for trained experts and recorded spike counts. Layout (little-endian):
//   "NSHARD01" | kind u32 | format version u32 | metadata length u64 | metadata (JSON) |
//   payload length u64 | payload | CRC-32 of everything before it (u32)
// Files are written atomically (temporary file, flush, rename), so a crash never leaves a
// half-written file that loads; truncation, corruption, another format version or another kind
// of file are reported with the file's name.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/responses.hpp"

namespace neuroshard::ensemble {

// Raised for a model file that cannot be used: corrupt, truncated, wrong version or kind, or
// made with another configuration.
class ModelFileError : public DataError {
 public:
  using DataError::DataError;
};

inline constexpr std::uint32_t kModelFormatVersion = 1;

// An expert's name, "expert-NNNN" by its block: its file's stem (expert-NNNN.nsx) and its name in
// hardware reports and exported files.
std::string expert_name(std::size_t block);

void save_expert(const std::filesystem::path& file, const ExpertModel& model);
// Loads and checks that the expert was made with `config_hash` (pass 0 to skip that check).
ExpertModel load_expert(const std::filesystem::path& file, std::uint64_t config_hash);

// Spike counts of one expert in one pass, with what produced them (checked on load).
struct RecordedCounts {
  std::size_t block = 0;
  std::string pass;           // "record" or "query"
  std::uint64_t inputs_hash = 0;  // identifies the images and the expert that answered them
  SpikeCounts counts;
};
void save_counts(const std::filesystem::path& file, const RecordedCounts& counts);
RecordedCounts load_counts(const std::filesystem::path& file, std::uint64_t inputs_hash);

}  // namespace neuroshard::ensemble
