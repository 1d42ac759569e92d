#pragma once
// From the experts' spike counts to one score per (query, place): hyperactive neurons (those that
// fire at theta_h or more reference places) are ignored; an expert's score for a place is the
// summed count of its non-ignored neurons assigned to that place divided by the number of neurons
// assigned to it (ignored ones included); a place with no assigned neuron scores 0.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/responses.hpp"

namespace neuroshard::ensemble {

// h_e: the number of recorded images at which each neuron fired at least once.
std::vector<std::uint32_t> place_activity(const SpikeCounts& record);

// One expert's part of the fusion.
struct ExpertAnswers {
  const ExpertModel* model;
  const SpikeCounts* queries;              // queries x neurons
  std::span<const std::uint32_t> activity;  // h_e from the record pass
};

struct FusedScores {
  Eigen::MatrixXd scores;    // queries x places (places counted from first_place)
  std::vector<bool> silent;  // queries with no spike in any expert
};

// theta_h = 0 keeps every neuron. Places are [first_place, first_place + places).
FusedScores fuse(std::span<const ExpertAnswers> experts, std::size_t first_place, std::size_t places,
                 std::uint32_t theta_h);

}  // namespace neuroshard::ensemble
