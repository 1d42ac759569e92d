#pragma once
// Which reference places are correct answers for each query. Queries and places are indices
// into the rows and columns of a score matrix (queries x places).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace neuroshard::ensemble {

class GroundTruth {
 public:
  // correct_places[q] lists the places that are correct for query q (any order, duplicates
  // allowed); a query with an empty list has no correct place and is always a miss.
  // Throws ParameterError for a place index >= places.
  GroundTruth(std::size_t places, const std::vector<std::vector<std::size_t>>& correct_places);

  // Traverses recorded at the same places in the same order. Query q was taken at place
  // q + first_query_place (the offset lets the queries and the places be different sub-ranges
  // of one traverse: e.g. queries 500..2760 against places 0..2760 give first_query_place 500,
  // queries 0..2760 against places 500..2760 give -500). Query q matches place p when
  // |q + first_query_place - p| <= tolerance; a query whose window lies outside [0, places)
  // has no correct place.
  static GroundTruth index_aligned(std::size_t queries, std::size_t places, std::size_t tolerance,
                                   std::ptrdiff_t first_query_place = 0);

  // A matrix of 0/1 in CSV, one row per query and one column per place (commas, optional
  // blanks around values, no header). Throws DataError naming the file when it cannot
  // be read, when its shape is not expected_queries x expected_places (both shapes named), or
  // when a value is not 0 or 1 (its row and column named, counted from 1 as in the file).
  static GroundTruth from_csv(const std::filesystem::path& file, std::size_t expected_queries,
                              std::size_t expected_places);

  // A .npy file (npy_file.hpp) in either of two forms:
  // - VPR-Bench's ground_truth_new.npy: one row per query, an object array of shape (queries, 2)
  //   whose row q is [q, [correct places...]], or of shape (queries,) whose item q is the list;
  //   a place is an index into the references in place order;
  // - a 2-D bool or 0/1 integer array of shape (places, queries), true where place p is correct
  //   for query q: the layout of the ground_truth.npy files an evaluation writes.
  // Throws DataError naming the file when it cannot be read, its shape is not one of these for
  // expected_queries and expected_places (both shapes named), a row's query index is not its
  // row, a place lies outside 0 .. expected_places - 1, or a value is not 0 or 1.
  static GroundTruth from_npy(const std::filesystem::path& file, std::size_t expected_queries,
                              std::size_t expected_places);

  // As a places x queries matrix in row-major order, 1 where place p is correct for query q.
  std::vector<std::uint8_t> places_by_queries() const;

  bool matches(std::size_t query, std::size_t place) const;
  // Correct places of a query in increasing order.
  std::span<const std::size_t> correct_places(std::size_t query) const;

  std::size_t queries() const { return row_begin_.size() - 1; }
  std::size_t places() const { return places_; }

 private:
  GroundTruth() = default;
  void append_query(std::vector<std::size_t> places_of_query);
  void check_query(std::size_t query) const;

  std::size_t places_ = 0;
  // Compressed rows: the correct places of query q are places_of_rows_[row_begin_[q] .. row_begin_[q+1]).
  std::vector<std::size_t> row_begin_{0};
  std::vector<std::size_t> places_of_rows_;
};

}  // namespace neuroshard::ensemble
