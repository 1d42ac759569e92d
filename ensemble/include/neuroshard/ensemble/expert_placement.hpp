#pragma once
// Which process holds which expert. Experts go to ranks in contiguous runs, in expert order, so
// that each rank scores one contiguous range of places (sequence matching reads a few places
// beyond its range), and the runs are balanced by the work they are expected to cost. The
// placement depends only on the work and the number of ranks; what an expert computes depends
// only on the seed and its block, never on the rank that holds it.
#include <cstddef>
#include <span>
#include <vector>

namespace neuroshard::ensemble {

// The rank of each expert, given each expert's expected work (any positive unit) and the number
// of ranks: expert i goes to the rank whose share [r W / n, (r + 1) W / n) of the total work W
// holds the middle of the expert's own work on the line of cumulative work. Every rank's work
// differs from W / n by at most the largest expert's; with more ranks than experts some ranks
// hold none. Throws ParameterError for ranks < 1 or a work that is not positive.
std::vector<int> place_experts(std::span<const double> work, int ranks);

}  // namespace neuroshard::ensemble
