#pragma once
// results.json as a file: the document of results_to_json with a checksum as its last field,
//   "checksum": "crc32:<8 hex digits>"
// the CRC-32 (IEEE 802.3, as zlib's crc32) of the file's bytes with those 8 digits written as
// "00000000". Any program can check it on the bytes alone, without parsing the JSON the same way;
// check_results_file does so and reads the document.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "neuroshard/ensemble/report.hpp"

namespace neuroshard::ensemble {

// The text of results.json for `results`.
std::string results_file_text(std::span<const MethodResult> results);

// Reads a results.json and checks its checksum and format version. Throws DataError naming the
// file when it cannot be read, is not valid JSON, has no checksum, a wrong one, or another format.
nlohmann::ordered_json check_results_file(const std::filesystem::path& file);

}  // namespace neuroshard::ensemble
