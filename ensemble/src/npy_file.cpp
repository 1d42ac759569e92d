#include "neuroshard/ensemble/npy_file.hpp"

#include <cstdint>
#include <fstream>
#include <optional>
#include <iterator>
#include <xtensor/xadapt.hpp>
#include <xtensor/xarray.hpp>
#include <xtensor/xnpy.hpp>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "pickled_array.hpp"

namespace neuroshard::ensemble {
namespace {

template <class T>
void write_matrix(const std::filesystem::path& file, std::span<const T> values, std::size_t rows, std::size_t cols) {
  if (values.size() != rows * cols)
    fail_parameter("write_npy {}: {} values for a {} x {} matrix", file.string(), values.size(), rows, cols);
  const std::vector<std::size_t> shape{rows, cols};
  const auto matrix = xt::adapt(values.data(), values.size(), xt::no_ownership(), shape);
  write_file_atomically(file, xt::dump_npy(matrix));
}

// The values of xtensor's loaded file as int64 in C order.
template <class T>
std::vector<std::int64_t> c_order_integers(xt::detail::npy_file&& loaded) {
  const xt::xarray<T, xt::layout_type::row_major> values = std::move(loaded).cast<T>();
  return {values.begin(), values.end()};
}

}  // namespace

void write_npy(const std::filesystem::path& file, std::span<const float> values, std::size_t rows, std::size_t cols) {
  write_matrix(file, values, rows, cols);
}

void write_npy(const std::filesystem::path& file, std::span<const std::uint8_t> bools, std::size_t rows,
               std::size_t cols) {
  // numpy's bool is one byte, 0 or 1: the same bytes as bool here.
  std::vector<char> as_bool(bools.begin(), bools.end());
  for (char& b : as_bool) b = b != 0;
  write_matrix(file, std::span<const bool>(reinterpret_cast<const bool*>(as_bool.data()), as_bool.size()), rows, cols);
}

NpyArray read_npy_indices(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) fail_data("cannot open '{}'", file.string());
  NpyArray array;
  array.file = file;
  // xtensor reads the header and the data of numeric arrays; it refuses object arrays, which are
  // pickles after the header.
  std::optional<xt::detail::npy_file> loaded;
  try {
    loaded.emplace(xt::detail::load_npy_file(stream));
  } catch (const std::exception& e) {
    std::ifstream again(file, std::ios::binary);
    std::string start(4096, '\0');
    again.read(start.data(), static_cast<std::streamsize>(start.size()));
    start.resize(static_cast<std::size_t>(again.gcount()));
    if (!start.starts_with("\x93NUMPY"))
      fail_data("'{}' is not a .npy file (it does not start with numpy's magic string)", file.string());
    if (start.find("'descr': '|O'") == std::string::npos)
      fail_data("'{}' is not a .npy file of numbers that can be read: {}", file.string(), e.what());
    const nlohmann::json decoded = decode_pickled_object_array(file);
    array.dtype = "|O";
    array.shape = decoded.at("shape").get<std::vector<std::size_t>>();
    array.objects = decoded.at("items");
    return array;
  }
  if (stream.fail())
    fail_data("'{}' is shorter than its .npy header says ({} data bytes expected)", file.string(), loaded->n_bytes());
  array.shape = loaded->m_shape;
  array.dtype = loaded->m_typestring;
  const std::string& t = array.dtype;
  if (t == "|b1") array.integers = c_order_integers<bool>(std::move(*loaded));
  else if (t == "|i1") array.integers = c_order_integers<std::int8_t>(std::move(*loaded));
  else if (t == "|u1") array.integers = c_order_integers<std::uint8_t>(std::move(*loaded));
  else if (t == "<i2") array.integers = c_order_integers<std::int16_t>(std::move(*loaded));
  else if (t == "<u2") array.integers = c_order_integers<std::uint16_t>(std::move(*loaded));
  else if (t == "<i4") array.integers = c_order_integers<std::int32_t>(std::move(*loaded));
  else if (t == "<u4") array.integers = c_order_integers<std::uint32_t>(std::move(*loaded));
  else if (t == "<i8") array.integers = c_order_integers<std::int64_t>(std::move(*loaded));
  else if (t == "<u8") {
    const xt::xarray<std::uint64_t, xt::layout_type::row_major> values = std::move(*loaded).cast<std::uint64_t>();
    for (const std::uint64_t v : values) {
      if (v > std::uint64_t(INT64_MAX)) fail_data("'{}' holds the value {}, beyond 2^63 - 1", file.string(), v);
      array.integers.push_back(static_cast<std::int64_t>(v));
    }
  } else {
    fail_data("'{}' holds numbers of dtype '{}', expected bool or integers (little-endian)", file.string(), t);
  }
  return array;
}

}  // namespace neuroshard::ensemble
