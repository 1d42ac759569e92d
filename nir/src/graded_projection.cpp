#include "neuroshard/nir/graded_projection.hpp"

#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::nir {

namespace {

class GradedProjection final : public ProjectionBase {
 public:
  GradedProjection(const ProjectionSite& site, Eigen::MatrixXf weights, std::size_t variable)
      : ProjectionBase(site.source, site.target, site.port), weights_(std::move(weights)), variable_(variable),
        values_(site.source.size()) {}

  Step max_delay_steps() const override { return 0; }
  std::size_t synapse_count() const override { return static_cast<std::size_t>(weights_.size()); }
  bool drives_without_spikes() const override { return true; }
  void deliver_pre(const StepContext&) override {
    for (std::size_t s = 0; s < values_.size(); ++s) values_[s] = float(source_.read(variable_, static_cast<Index>(s)));
    const Eigen::VectorXf added = weights_.transpose() * Eigen::Map<const Eigen::VectorXf>(values_.data(), Eigen::Index(values_.size()));
    for (Eigen::Index t = 0; t < added.size(); ++t) port_[t] += added[t];
    events_ += values_.size();
  }

 private:
  Eigen::MatrixXf weights_;
  std::size_t variable_;
  std::vector<float> values_;
};

}  // namespace

std::unique_ptr<ProjectionBase> GradedDense::build(const ProjectionSite& site) const {
  if (std::size_t(weights.rows()) != site.source.size() || std::size_t(weights.cols()) != site.target.size())
    fail_parameter("projection {} -> {}: graded weights are {}x{}, expected {}x{} (source size x target size)",
                   site.source.name(), site.target.name(), weights.rows(), weights.cols(), site.source.size(),
                   site.target.size());
  return std::make_unique<GradedProjection>(site, weights, site.source.variable_index(variable));
}

}  // namespace neuroshard::nir
