#pragma once
// The time step most tests run at, written out so that their expected values do not follow a
// change of the engine's default.
namespace neuroshard::test_support {
inline constexpr double kDt = 0.1;  // ms
}  // namespace neuroshard::test_support
