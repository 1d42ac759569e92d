#include "neuroshard/ensemble/fusion.hpp"

namespace neuroshard::ensemble {

std::vector<std::uint32_t> place_activity(const SpikeCounts& record) {
  std::vector<std::uint32_t> activity(static_cast<std::size_t>(record.cols()), 0);
  for (Eigen::Index r = 0; r < record.rows(); ++r)
    for (Eigen::Index e = 0; e < record.cols(); ++e) activity[static_cast<std::size_t>(e)] += record(r, e) > 0 ? 1 : 0;
  return activity;
}

FusedScores fuse(std::span<const ExpertAnswers> experts, std::size_t first_place, std::size_t places,
                 std::uint32_t theta_h) {
  if (experts.empty()) fail_parameter("fusion needs at least one expert");
  const Eigen::Index queries = experts.front().queries->rows();
  FusedScores fused{Eigen::MatrixXd::Zero(queries, static_cast<Eigen::Index>(places)),
                    std::vector<bool>(static_cast<std::size_t>(queries), true)};
  for (const ExpertAnswers& expert : experts) {
    const ExpertModel& model = *expert.model;
    const SpikeCounts& counts = *expert.queries;
    if (counts.rows() != queries)
      fail_parameter("expert {} answered {} queries, expected {}", model.block, counts.rows(), queries);
    if (model.first_place < first_place || model.first_place + model.places > first_place + places)
      fail_parameter("expert {} covers places {}..{}, outside the evaluated places {}..{}", model.block,
                     model.first_place, model.first_place + model.places - 1, first_place, first_place + places - 1);
    if (expert.activity.size() != model.assignment.size() || Eigen::Index(model.assignment.size()) != counts.cols())
      fail_parameter("expert {}: record activity, assignment and query counts disagree in size", model.block);
    std::vector<double> assigned(model.places, 0.0);
    for (std::int32_t place : model.assignment)
      if (place != kUnassigned) assigned[static_cast<std::size_t>(place)] += 1.0;
    const Eigen::Index offset = static_cast<Eigen::Index>(model.first_place - first_place);
    for (Eigen::Index q = 0; q < queries; ++q) {
      for (std::size_t e = 0; e < model.assignment.size(); ++e) {
        const std::uint16_t count = counts(q, static_cast<Eigen::Index>(e));
        if (count == 0) continue;
        fused.silent[static_cast<std::size_t>(q)] = false;
        const std::int32_t place = model.assignment[e];
        if (place == kUnassigned || (theta_h > 0 && expert.activity[e] >= theta_h)) continue;
        fused.scores(q, offset + place) += count / assigned[static_cast<std::size_t>(place)];
      }
    }
  }
  return fused;
}

}  // namespace neuroshard::ensemble
