#pragma once
// The expert's neurons, couplings and step (ensemble::expert_spec with the reference's shape) as
// the hardware layer reads them, with no weights yet: the base of the tests' hand-made and
// synthetic experts (hw::synthetic_expert), so that no test restates the expert's constants.
#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/hw/expert_network.hpp"

namespace neuroshard::test_support {

inline hw::ExpertNetwork hw_expert_shape() {
  const Eigen::MatrixXf no_weights = Eigen::MatrixXf::Zero(1, 1);
  hw::ExpertNetwork shape = hw::expert_network(
      ensemble::expert_spec({.inputs = 1, .excitatory = 1}, {}, models::Dense{no_weights}, {}, ensemble::ExpertDrive::Spikes,
                            false));
  shape.input_weights.resize(0, 0);
  shape.input_delays_ms.resize(0, 0);
  shape.theta_mv.clear();
  return shape;
}

}  // namespace neuroshard::test_support
