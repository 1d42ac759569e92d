#include "neuroshard/ensemble/ground_truth.hpp"

#include <algorithm>
#include <fstream>
#include <string>
#include <string_view>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"

namespace neuroshard::ensemble {
namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

// Splits a CSV line into its fields (no quoting: the file holds numbers only).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const auto comma = line.find(',', begin);
    fields.push_back(trim(line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return fields;
}

}  // namespace

GroundTruth::GroundTruth(std::size_t places, const std::vector<std::vector<std::size_t>>& correct_places)
    : places_(places) {
  for (std::size_t q = 0; q < correct_places.size(); ++q) {
    for (const std::size_t p : correct_places[q]) {
      if (p >= places) fail_parameter("ground truth: query {} lists place {}, expected a place < {}", q, p, places);
    }
    append_query(correct_places[q]);
  }
}

void GroundTruth::append_query(std::vector<std::size_t> places_of_query) {
  std::sort(places_of_query.begin(), places_of_query.end());
  places_of_query.erase(std::unique(places_of_query.begin(), places_of_query.end()), places_of_query.end());
  places_of_rows_.insert(places_of_rows_.end(), places_of_query.begin(), places_of_query.end());
  row_begin_.push_back(places_of_rows_.size());
}

GroundTruth GroundTruth::index_aligned(std::size_t queries, std::size_t places, std::size_t tolerance,
                                       std::ptrdiff_t first_query_place) {
  GroundTruth truth;
  truth.places_ = places;
  const auto place_count = static_cast<std::ptrdiff_t>(places);
  const auto window = static_cast<std::ptrdiff_t>(tolerance);
  std::vector<std::size_t> row;
  for (std::size_t q = 0; q < queries; ++q) {
    const std::ptrdiff_t own_place = static_cast<std::ptrdiff_t>(q) + first_query_place;
    row.clear();
    for (std::ptrdiff_t p = std::max<std::ptrdiff_t>(0, own_place - window);
         p <= std::min<std::ptrdiff_t>(place_count - 1, own_place + window); ++p) {
      row.push_back(static_cast<std::size_t>(p));
    }
    truth.append_query(row);
  }
  return truth;
}

GroundTruth GroundTruth::from_csv(const std::filesystem::path& file, std::size_t expected_queries,
                                  std::size_t expected_places) {
  const std::string name = file.string();
  std::ifstream stream(file);
  if (!stream) fail_data("cannot open ground truth file '{}'", name);

  const auto fail_shape = [&](std::size_t rows, std::size_t columns) {
    fail_data("ground truth file '{}' holds {} x {}, expected {} x {} (queries x places)", name, rows, columns,
              expected_queries, expected_places);
  };
  GroundTruth truth;
  truth.places_ = expected_places;
  std::size_t rows = 0;
  std::size_t columns = 0;
  std::vector<std::size_t> row;
  std::string line;
  while (std::getline(stream, line)) {
    if (trim(line).empty()) continue;  // tolerate blank lines, e.g. a trailing one
    const auto fields = split_fields(line);
    ++rows;
    if (rows == 1) columns = fields.size();
    if (fields.size() != columns) {
      fail_data("ground truth file '{}': row {} has {} columns, row 1 has {}; expected {} x {} (queries x places)",
                name, rows, fields.size(), columns, expected_queries, expected_places);
    }
    if (columns != expected_places || rows > expected_queries) {
      // Count the remaining rows so that the message states the whole actual shape.
      while (std::getline(stream, line)) rows += trim(line).empty() ? 0 : 1;
      fail_shape(rows, columns);
    }
    row.clear();
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (fields[c] == "1") {
        row.push_back(c);
      } else if (fields[c] != "0") {
        fail_data("ground truth file '{}': row {}, column {} holds '{}', expected 0 or 1", name, rows, c + 1, fields[c]);
      }
    }
    truth.append_query(row);
  }
  if (stream.bad()) fail_data("cannot read ground truth file '{}'", name);
  if (rows != expected_queries) fail_shape(rows, columns);
  return truth;
}

void GroundTruth::check_query(std::size_t query) const {
  if (query >= queries()) fail_parameter("ground truth: query {} out of range, expected < {}", query, queries());
}

std::span<const std::size_t> GroundTruth::correct_places(std::size_t query) const {
  check_query(query);
  return std::span<const std::size_t>(places_of_rows_).subspan(row_begin_[query],
                                                               row_begin_[query + 1] - row_begin_[query]);
}

bool GroundTruth::matches(std::size_t query, std::size_t place) const {
  if (place >= places_) fail_parameter("ground truth: place {} out of range, expected < {}", place, places_);
  const auto row = correct_places(query);
  return std::binary_search(row.begin(), row.end(), place);
}

}  // namespace neuroshard::ensemble
