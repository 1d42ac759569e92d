#include "neuroshard/ensemble/ground_truth.hpp"

#include <algorithm>
#include <fstream>
#include <string>
#include <string_view>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/npy_file.hpp"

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

GroundTruth GroundTruth::from_npy(const std::filesystem::path& file, std::size_t expected_queries,
                                  std::size_t expected_places) {
  const std::string name = file.string();
  const NpyArray array = read_npy_indices(file);
  std::string shape;
  for (const std::size_t extent : array.shape) shape += (shape.empty() ? "" : ", ") + std::to_string(extent);
  if (array.shape.size() == 1) shape += ",";
  GroundTruth truth;
  truth.places_ = expected_places;
  if (array.is_object()) {
    const bool pairs = array.shape.size() == 2 && array.shape[1] == 2;
    if (!(pairs || array.shape.size() == 1) || array.shape[0] != expected_queries)
      fail_data("ground truth file '{}' is an object array of shape ({}), expected ({}, 2) or ({},): one row per query",
                name, shape, expected_queries, expected_queries);
    std::vector<std::size_t> row;
    for (std::size_t q = 0; q < expected_queries; ++q) {
      const nlohmann::json& places = pairs ? array.objects[2 * q + 1] : array.objects[q];
      if (pairs && array.objects[2 * q] != nlohmann::json(q))
        fail_data("ground truth file '{}': row {} starts with query index {}, expected {} (rows in query order)", name, q,
                  array.objects[2 * q].dump(), q);
      row.clear();
      for (const nlohmann::json& place : places.is_array() ? places : nlohmann::json::array({places})) {
        if (!place.is_number_integer() || place.get<std::int64_t>() < 0 ||
            place.get<std::int64_t>() >= static_cast<std::int64_t>(expected_places))
          fail_data("ground truth file '{}': query {} lists place {}, expected a place in 0 .. {}", name, q, place.dump(),
                    expected_places - 1);
        row.push_back(place.get<std::size_t>());
      }
      truth.append_query(row);
    }
    return truth;
  }
  if (array.shape.size() != 2 || array.shape[0] != expected_places || array.shape[1] != expected_queries)
    fail_data("ground truth file '{}' is an array of shape ({}), expected ({}, {}): places x queries", name, shape,
              expected_places, expected_queries);
  std::vector<std::vector<std::size_t>> rows(expected_queries);
  for (std::size_t p = 0; p < expected_places; ++p)
    for (std::size_t q = 0; q < expected_queries; ++q) {
      const std::int64_t value = array.integers[p * expected_queries + q];
      if (value == 1) rows[q].push_back(p);
      else if (value != 0)
        fail_data("ground truth file '{}': place {}, query {} holds {}, expected 0 or 1", name, p, q, value);
    }
  for (auto& row : rows) truth.append_query(std::move(row));
  return truth;
}

std::vector<std::uint8_t> GroundTruth::places_by_queries() const {
  std::vector<std::uint8_t> matrix(places_ * queries(), 0);
  for (std::size_t q = 0; q < queries(); ++q)
    for (const std::size_t p : correct_places(q)) matrix[p * queries() + q] = 1;
  return matrix;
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
