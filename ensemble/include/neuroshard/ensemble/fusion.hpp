#pragma once
// From the experts' spike counts to one score per (query, place): hyperactive neurons (those that
// fire at theta_h or more reference places) are ignored; an expert's score for a place is the
// summed count of its non-ignored neurons assigned to that place divided by the number of neurons
// assigned to it (ignored ones included); a place with no assigned neuron scores 0.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string_view>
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
  // FusionRule::FirstSpike only: the queries' first-spike steps and the steps of a presentation.
  const FirstSpikeSteps* first_spikes = nullptr;
  std::size_t presentation_steps = 0;
};

struct FusedScores {
  Eigen::MatrixXd scores;    // queries x places (places counted from first_place)
  std::vector<bool> silent;  // queries with no spike in any expert
};

// How counts become scores (the reference is MeanCount; the others are named variants).
enum class FusionRule {
  MeanCount,            // sum of assigned counts / assigned neurons (the reference)
  InverseActivity,      // each count weighted by log((R + 1) / (h_e + 1)), R = recorded places: neurons
                        // that fire everywhere say little (a soft form of removing hyperactive neurons)
  PerExpertNormalised,  // each expert's scores for a query divided by their sum (the expert's total), so
                        // that no expert wins by being more excitable than the others
  FirstSpike,           // time to first spike: a place scores (S - s) / S, s the earliest first-spike step
                        // of its non-ignored neurons and S the steps of a presentation (0 when none fired),
                        // plus its per-expert-normalised count / (2 S) to order equal steps. The neuron
                        // with the strongest drive crosses threshold first, before lateral inhibition
                        // acts: a comparison of drives across experts that counts under inhibition lack
};

std::string_view to_string(FusionRule rule);

// theta_h = 0 keeps every neuron. Places are [first_place, first_place + places).
// recorded_places is R, the number of images of the record pass (InverseActivity only).
FusedScores fuse(std::span<const ExpertAnswers> experts, std::size_t first_place, std::size_t places,
                 std::uint32_t theta_h, FusionRule rule = FusionRule::MeanCount, std::size_t recorded_places = 0);

}  // namespace neuroshard::ensemble
