#include "neuroshard/ensemble/result_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <string_view>

#include "crc32.hpp"
#include "neuroshard/ensemble/data_error.hpp"

namespace neuroshard::ensemble {

namespace {

constexpr std::string_view kChecksumField = "\"checksum\": \"crc32:";
constexpr std::string_view kZeros = "00000000";
constexpr int kResultsFormatVersion = 1;

}  // namespace

std::string results_file_text(std::span<const MethodResult> results) {
  nlohmann::ordered_json document = results_to_json(results);
  document["checksum"] = fmt::format("crc32:{}", kZeros);
  std::string text = document.dump(2) + '\n';
  // The checksum is the last field, so its digits are the last occurrence of the field's text.
  const std::size_t digits = text.rfind(kChecksumField) + kChecksumField.size();
  const std::string value = fmt::format("{:08x}", crc32(text));
  text.replace(digits, kZeros.size(), value);
  return text;
}

nlohmann::ordered_json check_results_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_data("cannot open results file {}", file.string());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t field = text.rfind(kChecksumField);
  if (field == std::string::npos || text.size() < field + kChecksumField.size() + kZeros.size())
    fail_data("results file {} has no checksum (\"checksum\": \"crc32:...\"); it is incomplete or not a results file",
              file.string());
  const std::size_t digits = field + kChecksumField.size();
  const std::string stored = text.substr(digits, kZeros.size());
  text.replace(digits, kZeros.size(), kZeros);
  const std::string computed = fmt::format("{:08x}", crc32(text));
  if (stored != computed)
    fail_data("results file {} is corrupted or was edited: its checksum is {}, its content gives {}", file.string(),
              stored, computed);
  nlohmann::ordered_json document;
  try {
    document = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail_data("results file {} is not valid JSON: {}", file.string(), e.what());
  }
  if (!document.is_object() || document.value("format", "") != "neuroshard-results")
    fail_data("{} is not a neuroshard results file (format is not \"neuroshard-results\")", file.string());
  if (document.value("format_version", 0) != kResultsFormatVersion)
    fail_data("results file {} has format version {}; this build reads version {}", file.string(),
              document.value("format_version", 0), kResultsFormatVersion);
  document["checksum"] = fmt::format("crc32:{}", stored);
  return document;
}

}  // namespace neuroshard::ensemble
