#pragma once
// Score matrices (queries x places) held in column blocks by the ranks of a communicator, each
// rank the places of its own experts, and what evaluation needs of them gathered on rank 0: the
// ranking of the whole matrix (ranked_places.hpp) and the silent queries. Rankings are merged on
// the way (a reduction), so for evaluation the memory of rank 0 grows with the queries, not with
// the places or the ranks; only the similarity files (similarity_files.hpp) need a whole matrix
// there, one at a time, in float32.
// Every function here is collective.
#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

#include "neuroshard/ensemble/communicator.hpp"
#include "neuroshard/ensemble/ranked_places.hpp"
#include "neuroshard/ensemble/similarity_files.hpp"

namespace neuroshard::ensemble {

struct ScoreBlock {
  Eigen::MatrixXd columns;     // queries x own places (a rank without places has none)
  std::size_t first_place = 0;  // of the first column, counted in the whole matrix
  std::size_t places = 0;       // of the whole matrix
};

// The ranking of the whole matrix on rank 0, merged along a tree of the ranks (rank 0 holds one
// ranking at a time); an empty ranking on the other ranks.
RankedPlaces gather_ranking(const Communicator& comm, const ScoreBlock& block);

// The whole matrix as float32 similarity on rank 0, each rank's columns its rows, with -inf for the
// queries of `silent` (rank 0's, from gather_silent; may be empty); empty on the other ranks.
SimilarityMatrix gather_similarity(const Communicator& comm, const ScoreBlock& block, const std::vector<bool>& silent);

// The queries silent on every rank, on rank 0 (empty on the others).
std::vector<bool> gather_silent(const Communicator& comm, const std::vector<bool>& silent);

// Each rank's own columns of sequence_scores(whole matrix, L), for each L of `lengths`: the
// maximum and the minimum of the whole matrix and the min(L - 1, first_place) columns a window
// reaches before the block come from the other ranks (the previous ones, in rank order: the
// ranks hold consecutive blocks of places). Throws ParameterError when an L < 1, on every rank.
std::vector<ScoreBlock> sequence_blocks(const Communicator& comm, const ScoreBlock& block, std::span<const int> lengths);

}  // namespace neuroshard::ensemble
