#pragma once
// Arrays in numpy's .npy format, the form in which place-recognition tools exchange similarity
// and ground-truth matrices. Numeric arrays are written and read by xtensor (Debian's
// libxtensor-dev); numpy stores an object array (dtype 'O', e.g. VPR-Bench's lists of correct
// places) pickled, and such a file is decoded by Python's own pickle module instead
// (pickled_array.hpp), with only numpy's array classes allowed.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace neuroshard::ensemble {

// Writes a row-major rows x cols matrix as a C-order .npy file (float32 '<f4', or bool '|b1'
// with one byte a value), atomically. Throws ParameterError when values.size() != rows * cols.
void write_npy(const std::filesystem::path& file, std::span<const float> values, std::size_t rows, std::size_t cols);
void write_npy(const std::filesystem::path& file, std::span<const std::uint8_t> bools, std::size_t rows,
               std::size_t cols);

// What a .npy file holds, reduced to what index arrays need.
struct NpyArray {
  std::filesystem::path file;
  std::vector<std::size_t> shape;
  std::string dtype;  // as the file names it: "|b1", "<i8", "|O", ...
  // A bool or integer array: its values in C order (row-major), whatever the file's order.
  std::vector<std::int64_t> integers;
  // An object array: its items in C order, each an integer or a list of integers (from a list,
  // a tuple or a 1-D integer array in the file).
  nlohmann::json objects;
  bool is_object() const { return dtype == "|O"; }
};

// Reads a .npy file of booleans or integers (any width, native byte order) or a pickled object
// array of integers and lists of integers. Throws DataError naming the file when it cannot be
// read, is not a .npy file, is shorter than its header says, or holds another kind of array.
NpyArray read_npy_indices(const std::filesystem::path& file);

}  // namespace neuroshard::ensemble
