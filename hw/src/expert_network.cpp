#include "neuroshard/hw/expert_network.hpp"

#include <algorithm>
#include <cmath>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/random.hpp"

namespace neuroshard::hw {

void ExpertNetwork::validate() const {
  if (input_weights.size() == 0) fail_parameter("expert '{}': input_weights is empty", name);
  if (input_delays_ms.rows() != input_weights.rows() || input_delays_ms.cols() != input_weights.cols())
    fail_parameter("expert '{}': input_delays_ms is {}x{}, expected {}x{} like input_weights", name,
                   input_delays_ms.rows(), input_delays_ms.cols(), input_weights.rows(), input_weights.cols());
  if (theta_mv.size() != excitatory_size())
    fail_parameter("expert '{}': theta_mv has {} values, expected {} (one per excitatory neuron)", name, theta_mv.size(),
                   excitatory_size());
  for (Eigen::Index i = 0; i < input_weights.rows(); ++i)
    for (Eigen::Index j = 0; j < input_weights.cols(); ++j) {
      // Written so that NaN fails too.
      if (!(input_weights(i, j) >= 0.f && input_weights(i, j) <= 1.f))
        fail_parameter("expert '{}': input_weights({}, {}) = {}, expected a value in [0, 1]", name, i, j,
                       input_weights(i, j));
      if (!(input_delays_ms(i, j) >= 0.f))
        fail_parameter("expert '{}': input_delays_ms({}, {}) = {}, expected >= 0", name, i, j, input_delays_ms(i, j));
    }
  for (std::size_t j = 0; j < theta_mv.size(); ++j)
    if (!std::isfinite(theta_mv[j])) fail_parameter("expert '{}': theta_mv[{}] is not finite", name, j);
  if (!(excitatory_to_inhibitory >= 0.f))
    fail_parameter("expert '{}': excitatory_to_inhibitory must be >= 0, got {}", name, excitatory_to_inhibitory);
  if (!(inhibitory_to_excitatory >= 0.f))
    fail_parameter("expert '{}': inhibitory_to_excitatory must be >= 0, got {}", name, inhibitory_to_excitatory);
  require_positive("dt_ms", dt_ms);
}

ExpertNetwork synthetic_expert(std::span<const std::vector<float>> prototypes, const SyntheticExpertOptions& o) {
  if (prototypes.empty()) fail_parameter("synthetic_expert: needs at least one prototype pattern");
  const std::size_t inputs = prototypes.front().size();
  for (const auto& p : prototypes)
    if (p.size() != inputs || inputs == 0)
      fail_parameter("synthetic_expert: every prototype must have the same, non-zero size; got {} and {}", inputs, p.size());
  if (o.excitatory == 0) fail_parameter("synthetic_expert: excitatory must be > 0");
  RandomStream rng(o.seed, {0x5e7e});
  ExpertNetwork e;
  e.name = "synthetic";
  e.input_weights.resize(static_cast<Eigen::Index>(inputs), static_cast<Eigen::Index>(o.excitatory));
  e.input_delays_ms.resize(e.input_weights.rows(), e.input_weights.cols());
  for (std::size_t j = 0; j < o.excitatory; ++j) {
    const auto& prototype = prototypes[j % prototypes.size()];
    double sum = 0;
    for (std::size_t i = 0; i < inputs; ++i) {
      const double w = std::pow(std::clamp<double>(prototype[i], 0.0, 1.0), o.sharpness) + o.noise * rng.uniform();
      e.input_weights(Eigen::Index(i), Eigen::Index(j)) = float(w);
      sum += w;
    }
    const double scale = sum > 0 ? o.weight_sum / sum : 0.0;
    for (std::size_t i = 0; i < inputs; ++i) {
      float& w = e.input_weights(Eigen::Index(i), Eigen::Index(j));
      w = std::clamp(float(w * scale), 0.f, 1.f);
      e.input_delays_ms(Eigen::Index(i), Eigen::Index(j)) = float(o.max_delay_ms * rng.uniform());
    }
    e.theta_mv.push_back(float(o.theta_min_mv + (o.theta_max_mv - o.theta_min_mv) * rng.uniform()));
  }
  return e;
}

}  // namespace neuroshard::hw
