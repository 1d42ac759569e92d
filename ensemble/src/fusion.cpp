#include "neuroshard/ensemble/fusion.hpp"

#include <algorithm>
#include <cmath>

namespace neuroshard::ensemble {

namespace {

// A neuron that speaks for no place: unassigned, or hyperactive at this theta_h.
bool ignored(const ExpertAnswers& expert, std::size_t neuron, std::uint32_t theta_h) {
  return expert.model->assignment[neuron] == kUnassigned || (theta_h > 0 && expert.activity[neuron] >= theta_h);
}

// FusionRule::FirstSpike for one query of one expert: `places` holds the per-expert-normalised
// counts, which only order places whose earliest first spikes share a step. `earliest` is scratch
// space, one entry per place.
template <class Segment>
void to_first_spike_scores(const ExpertAnswers& expert, Eigen::Index query, std::uint32_t theta_h, Segment places,
                           std::vector<std::uint16_t>& earliest) {
  const ExpertModel& model = *expert.model;
  earliest.assign(model.places, kNoFirstSpike);
  for (std::size_t e = 0; e < model.assignment.size(); ++e) {
    if (ignored(expert, e, theta_h)) continue;
    auto& first = earliest[static_cast<std::size_t>(model.assignment[e])];
    first = std::min(first, (*expert.first_spikes)(query, static_cast<Eigen::Index>(e)));
  }
  const double steps = static_cast<double>(expert.presentation_steps);
  for (std::size_t p = 0; p < model.places; ++p) {
    const auto at = static_cast<Eigen::Index>(p);
    places(at) = earliest[p] == kNoFirstSpike ? 0.0 : (steps - earliest[p]) / steps + places(at) / (2.0 * steps);
  }
}

}  // namespace

std::vector<std::uint32_t> place_activity(const SpikeCounts& record) {
  std::vector<std::uint32_t> activity(static_cast<std::size_t>(record.cols()), 0);
  for (Eigen::Index r = 0; r < record.rows(); ++r)
    for (Eigen::Index e = 0; e < record.cols(); ++e) activity[static_cast<std::size_t>(e)] += record(r, e) > 0 ? 1 : 0;
  return activity;
}

std::string_view to_string(FusionRule rule) {
  switch (rule) {
    case FusionRule::MeanCount: return "mean-count";
    case FusionRule::InverseActivity: return "inverse-activity";
    case FusionRule::PerExpertNormalised: return "per-expert-normalised";
    case FusionRule::FirstSpike: return "first-spike";
  }
  return "?";
}

FusedScores fuse(std::span<const ExpertAnswers> experts, std::size_t first_place, std::size_t places,
                 std::uint32_t theta_h, FusionRule rule, std::size_t recorded_places) {
  if (rule == FusionRule::InverseActivity && recorded_places == 0)
    fail_parameter("inverse-activity fusion needs the number of recorded places, got 0");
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
    if (rule == FusionRule::FirstSpike &&
        (!expert.first_spikes || expert.first_spikes->rows() != counts.rows() ||
         expert.first_spikes->cols() != counts.cols() || expert.presentation_steps == 0))
      fail_parameter("expert {}: first-spike fusion needs the queries' first-spike steps ({} x {}) and the steps of a "
                     "presentation", model.block, counts.rows(), counts.cols());
    std::vector<double> assigned(model.places, 0.0);
    for (std::int32_t place : model.assignment)
      if (place != kUnassigned) assigned[static_cast<std::size_t>(place)] += 1.0;
    std::vector<double> weight(model.assignment.size(), 1.0);
    if (rule == FusionRule::InverseActivity)
      for (std::size_t e = 0; e < weight.size(); ++e)
        weight[e] = std::log(static_cast<double>(recorded_places + 1) / static_cast<double>(expert.activity[e] + 1));
    const Eigen::Index offset = static_cast<Eigen::Index>(model.first_place - first_place);
    std::vector<std::uint16_t> earliest;  // FirstSpike scratch, reused for every query
    for (Eigen::Index q = 0; q < queries; ++q) {
      double total = 0.0;
      for (std::size_t e = 0; e < model.assignment.size(); ++e) {
        const std::uint16_t count = counts(q, static_cast<Eigen::Index>(e));
        if (count == 0) continue;
        fused.silent[static_cast<std::size_t>(q)] = false;
        if (ignored(expert, e, theta_h)) continue;
        const auto place = static_cast<std::size_t>(model.assignment[e]);
        const double score = weight[e] * count / assigned[place];
        fused.scores(q, offset + static_cast<Eigen::Index>(place)) += score;
        total += score;
      }
      if ((rule == FusionRule::PerExpertNormalised || rule == FusionRule::FirstSpike) && total > 0.0)
        fused.scores.row(q).segment(offset, static_cast<Eigen::Index>(model.places)) /= total;
      if (rule == FusionRule::FirstSpike)
        to_first_spike_scores(expert, q, theta_h,
                              fused.scores.row(q).segment(offset, static_cast<Eigen::Index>(model.places)), earliest);
    }
  }
  return fused;
}

}  // namespace neuroshard::ensemble
