#pragma once
// Errors raised while reading place-recognition data: images, traverses and frame lists. Every
// message names the file or folder at fault, so a user can fix the data without a debugger.
#include <fmt/format.h>

#include "neuroshard/core/error.hpp"

namespace neuroshard::ensemble {

class DataError : public Error {
 public:
  using Error::Error;
};

template <class... Args>
[[noreturn]] void fail_data(fmt::format_string<Args...> format, Args&&... args) {
  throw DataError(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace neuroshard::ensemble
