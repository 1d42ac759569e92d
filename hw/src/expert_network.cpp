#include "neuroshard/hw/expert_network.hpp"

#include <algorithm>
#include <cmath>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/models/connectivity.hpp"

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

namespace {

template <class M>
const PopulationSpec& population_of_model(const NetworkSpec& spec, std::string_view role, const std::string& expert) {
  const PopulationSpec* found = nullptr;
  for (const auto& p : spec.populations) {
    if (!p.model.is<M>()) continue;
    if (found)
      fail_parameter("expert '{}': two populations of model '{}' ('{}', '{}'); the {} one must be the only one",
                     expert, M::name, found->name, p.name, role);
    found = &p;
  }
  if (!found) fail_parameter("expert '{}': no population of model '{}' (the {} neurons)", expert, M::name, role);
  return *found;
}

template <class C>
const C& connectivity_into(const NetworkSpec& spec, std::string_view source, std::string_view target,
                           std::string_view port, const std::string& expert) {
  for (const auto& j : spec.projections)
    if ((source.empty() || j.source == source) && j.target == target && j.port == port && j.wiring.is<C>())
      return j.wiring.connectivity<C>();
  fail_parameter("expert '{}': no {} projection {} -> {} (port {})", expert, connectivity_name<C>(),
                 source.empty() ? "(the input)" : source, target, port);
}

}  // namespace

ExpertNetwork expert_network(const NetworkSpec& spec, std::string name) {
  ExpertNetwork network;
  network.name = std::move(name);
  const auto& exc = population_of_model<models::LifCondAdaptive>(spec, "excitatory", network.name);
  const auto& inh = population_of_model<models::LifCond>(spec, "inhibitory", network.name);
  network.excitatory = exc.model.parameters<models::LifCondAdaptive>();
  network.inhibitory = inh.model.parameters<models::LifCond>();
  const auto& input = connectivity_into<models::Dense>(spec, {}, exc.name, "ge", network.name);
  network.input_weights = input.weights;
  network.input_delays_ms = input.delays_ms.size() > 0
                                ? input.delays_ms
                                : Eigen::MatrixXf::Constant(input.weights.rows(), input.weights.cols(),
                                                            static_cast<float>(input.delay_ms));
  if (const auto* theta = exc.find_values("theta"))
    network.theta_mv.assign(theta->values.begin(), theta->values.end());
  else
    network.theta_mv.assign(exc.size, static_cast<float>(network.excitatory.theta_init_mv));
  network.excitatory_to_inhibitory = connectivity_into<models::OneToOne>(spec, exc.name, inh.name, "ge", network.name).weight;
  network.inhibitory_to_excitatory =
      connectivity_into<models::AllToAllButSelf>(spec, inh.name, exc.name, "gi", network.name).weight;
  network.dt_ms = spec.partition.dt_ms;
  network.validate();
  return network;
}

ExpertNetwork synthetic_expert(const ExpertNetwork& shape, std::span<const std::vector<float>> prototypes,
                               const SyntheticExpertOptions& o) {
  if (prototypes.empty()) fail_parameter("synthetic_expert: needs at least one prototype pattern");
  const std::size_t inputs = prototypes.front().size();
  for (const auto& p : prototypes)
    if (p.size() != inputs || inputs == 0)
      fail_parameter("synthetic_expert: every prototype must have the same, non-zero size; got {} and {}", inputs, p.size());
  if (o.excitatory == 0) fail_parameter("synthetic_expert: excitatory must be > 0");
  RandomStream rng(o.seed, {0x5e7e});
  ExpertNetwork e = shape;
  e.name = "synthetic";
  e.theta_mv.clear();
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
