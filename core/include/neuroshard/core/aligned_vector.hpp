#pragma once
// Storage for the arrays the per-step loops sweep as vectors: state of a population, sums of
// arrivals, synaptic weights. Starting each on a cache line (64 bytes, the width of an AVX-512
// register) keeps every full-width load and store within one line; at the heap's 16-byte
// alignment an array that does not happen to start on a line has all of them straddle two lines,
// and each such access counts twice.
#include <boost/align/aligned_allocator.hpp>

#include <cstddef>
#include <vector>

namespace neuroshard {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
using AlignedVector = std::vector<T, boost::alignment::aligned_allocator<T, kCacheLine>>;

}  // namespace neuroshard
