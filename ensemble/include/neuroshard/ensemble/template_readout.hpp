#pragma once
// The experts' learned input weights read as templates, without spikes: the score of query q for
// place p is the highest Pearson correlation between q's pixels and the input weights of a neuron
// assigned to p. Trained weights follow their places' reference images closely, so this is the
// most a readout of the same weights could recognise by matching: a diagnostic ceiling for the
// spiking answers, reported beside them.
#include <Eigen/Core>

#include <span>

#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/preprocess.hpp"

namespace neuroshard::ensemble {

// A queries x places matrix for places first_place .. first_place + places - 1, which must hold
// every place of every expert. A place with no assigned neuron scores -1 (the lowest correlation);
// a constant image or weight vector correlates 0 with everything. `threads` workers share the
// experts (0: every hardware thread); the result does not depend on the thread count. A gain (one
// per pixel) scales the query pixels first, as it scales the rates the experts are shown.
Eigen::MatrixXd template_scores(std::span<const ExpertModel> experts, std::span<const PlaceImage> queries,
                                std::size_t first_place, std::size_t places, unsigned threads = 0,
                                std::span<const float> gain = {});

// The same for the queries' input vectors (inputs x queries, e.g. the rates input_rates gives, so
// that the correlation sees what the experts see whatever the input coding).
Eigen::MatrixXd template_scores_of_inputs(std::span<const ExpertModel> experts, Eigen::MatrixXf inputs,
                                          std::size_t first_place, std::size_t places, unsigned threads = 0);

}  // namespace neuroshard::ensemble
