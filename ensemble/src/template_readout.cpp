#include "neuroshard/ensemble/template_readout.hpp"

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/simulator.hpp"

namespace neuroshard::ensemble {

namespace {

// Each column centred and scaled to unit length (a constant column becomes zero), so that the
// dot product of two such columns is their correlation.
Eigen::MatrixXf unit_centred_columns(Eigen::MatrixXf m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    m.col(j).array() -= m.col(j).mean();
    const float norm = m.col(j).norm();
    m.col(j) = norm > 0 ? Eigen::VectorXf(m.col(j) / norm) : Eigen::VectorXf::Zero(m.rows());
  }
  return m;
}

}  // namespace

Eigen::MatrixXd template_scores(std::span<const ExpertModel> experts, std::span<const PlaceImage> queries,
                                std::size_t first_place, std::size_t places, unsigned threads,
                                std::span<const float> gain) {
  Eigen::MatrixXf pixels(Eigen::Index(kPlaceSide * kPlaceSide), Eigen::Index(queries.size()));
  if (!gain.empty() && gain.size() != std::size_t(pixels.rows()))
    fail_parameter("template_scores: {} gains, expected one per pixel ({})", gain.size(), pixels.rows());
  for (std::size_t q = 0; q < queries.size(); ++q)
    for (std::size_t i = 0; i < queries[q].size(); ++i)
      pixels(Eigen::Index(i), Eigen::Index(q)) = float(queries[q][i]) * (gain.empty() ? 1.f : gain[i]);
  return template_scores_of_inputs(experts, std::move(pixels), first_place, places, threads);
}

Eigen::MatrixXd template_scores_of_inputs(std::span<const ExpertModel> experts, Eigen::MatrixXf inputs,
                                          std::size_t first_place, std::size_t places, unsigned threads) {
  const Eigen::Index query_count = inputs.cols();
  const Eigen::MatrixXf images = unit_centred_columns(std::move(inputs));
  for (const ExpertModel& e : experts) {
    if (e.weights.rows() != images.rows())
      fail_parameter("template_scores: expert {} has {} inputs, the queries {}", e.block, e.weights.rows(),
                     images.rows());
    if (e.first_place < first_place || e.first_place + e.places > first_place + places)
      fail_parameter("template_scores: expert {} covers places {}..{}, outside the scored places {}..{}", e.block,
                     e.first_place, e.first_place + e.places - 1, first_place, first_place + places - 1);
  }
  Eigen::MatrixXd scores = Eigen::MatrixXd::Constant(query_count, Eigen::Index(places), -1.0);
  // Experts cover disjoint places, so each worker writes its own columns.
  parallel_for(experts.size(), threads, [&](std::size_t k) {
    const ExpertModel& e = experts[k];
    const Eigen::MatrixXf correlation = images.transpose() * unit_centred_columns(e.weights);  // queries x neurons
    for (std::size_t n = 0; n < e.assignment.size(); ++n) {
      if (e.assignment[n] == kUnassigned) continue;
      const auto column = Eigen::Index(e.first_place - first_place + std::size_t(e.assignment[n]));
      scores.col(column) = scores.col(column).cwiseMax(correlation.col(Eigen::Index(n)).cast<double>());
    }
  });
  return scores;
}

}  // namespace neuroshard::ensemble
