#pragma once
// A 64-bit hash that is the same on every machine and in every build (FNV-1a): it keys files kept
// on disk (trained experts, recorded spike counts), so its values must never change.
#include <cstdint>
#include <span>
#include <string_view>

namespace neuroshard::ensemble {

// The hash of no bytes; a hash over several pieces starts here and passes each result on.
inline constexpr std::uint64_t kStableHashStart = 0xcbf29ce484222325ull;

namespace detail {
inline constexpr std::uint64_t kStableHashPrime = 0x100000001b3ull;
}

// The hash of `bytes` appended to whatever `previous` is the hash of.
constexpr std::uint64_t stable_hash(std::span<const std::uint8_t> bytes, std::uint64_t previous = kStableHashStart) {
  for (const std::uint8_t b : bytes) previous = (previous ^ b) * detail::kStableHashPrime;
  return previous;
}

// The same over the bytes of a text.
constexpr std::uint64_t stable_hash(std::string_view text, std::uint64_t previous = kStableHashStart) {
  for (const char c : text) previous = (previous ^ static_cast<unsigned char>(c)) * detail::kStableHashPrime;
  return previous;
}

// The published FNV-1a test values: a change of the arithmetic fails the build.
static_assert(stable_hash("") == 0xcbf29ce484222325ull);
static_assert(stable_hash("a") == 0xaf63dc4c8601ec8cull);
static_assert(stable_hash("foobar") == 0x85944171f73967e8ull);
static_assert(stable_hash("bar", stable_hash("foo")) == stable_hash("foobar"));

}  // namespace neuroshard::ensemble
