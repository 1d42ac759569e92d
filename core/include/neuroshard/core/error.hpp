#pragma once
// Errors raised by neuroshard. Every message names the offending parameter, file or value and
// says what was expected, so that a user can fix the input without reading the source.
#include <fmt/format.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace neuroshard {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A model, projection or run was given a value outside its domain.
class ParameterError : public Error {
 public:
  using Error::Error;
};

template <class... Args>
[[noreturn]] void fail_parameter(fmt::format_string<Args...> format, Args&&... args) {
  throw ParameterError(fmt::format(format, std::forward<Args>(args)...));
}

// Checks shared by every model's parameter validation.
inline void require_positive(std::string_view name, double value) {
  if (!(value > 0.0)) fail_parameter("{} must be > 0, got {}", name, value);
}
inline void require_non_negative(std::string_view name, double value) {
  if (!(value >= 0.0)) fail_parameter("{} must be >= 0, got {}", name, value);
}
inline void require_in_range(std::string_view name, std::int64_t value, std::int64_t lo, std::int64_t hi) {
  if (value < lo || value > hi) fail_parameter("{} must be in {} .. {}, got {}", name, lo, hi, value);
}

}  // namespace neuroshard
