#pragma once
// A projection of values rather than spikes: every step it adds weights x (the source's variable,
// for example a NIR LI node's v) into the target's port. It is how a non-spiking NIR node's output
// reaches the nodes it feeds; it has no delay, so it takes effect when its source delivers
// (Schedule::ByPopulation: in the same step for a later target).
#include <Eigen/Core>
#include <memory>
#include <string>

#include "neuroshard/core/projection.hpp"
#include "neuroshard/core/projection_site.hpp"

namespace neuroshard::nir {

struct GradedDense {
  static constexpr std::string_view name = "graded_dense";
  Eigen::MatrixXf weights;  // sources x targets
  std::string variable = "v";
  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

}  // namespace neuroshard::nir
