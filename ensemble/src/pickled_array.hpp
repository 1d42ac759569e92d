#pragma once
// numpy saves an object array (dtype 'O') as a pickle after the .npy header. No C++ library
// reads pickles, so the file is decoded by Python's own pickle module, run as `python3 -I` (no
// numpy needed): an unpickler that allows only numpy's ndarray, dtype and scalar classes, and
// stand-ins for them, so nothing a file names is ever executed.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace neuroshard::ensemble {

// {"shape": [...], "items": [...]}: the items in C order, each an integer or a list of integers.
// Throws DataError naming the file when python3 cannot be started or the file is not an object
// array of integers and lists of integers (saying what it holds instead).
nlohmann::json decode_pickled_object_array(const std::filesystem::path& file);

}  // namespace neuroshard::ensemble
