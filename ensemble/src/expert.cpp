#include "neuroshard/ensemble/expert.hpp"

#include <numeric>

namespace neuroshard::ensemble {

ExpertModel initial_expert(const ExpertConfig& config, std::uint64_t seed, std::size_t block, std::size_t first_place,
                           std::size_t places) {
  ExpertModel model;
  model.block = block;
  model.first_place = first_place;
  model.places = places;
  model.seed = seed;
  model.config_hash = config.training_hash();
  const auto n_in = static_cast<Eigen::Index>(config.inputs), n_e = static_cast<Eigen::Index>(config.excitatory);
  RandomStream weights(seed, {block, 0x57});  // "W"
  RandomStream delays(seed, {block, 0x44});   // "D"
  model.weights.resize(n_in, n_e);
  model.delays_ms.resize(n_in, n_e);
  for (Eigen::Index i = 0; i < n_in; ++i)
    for (Eigen::Index j = 0; j < n_e; ++j)
      model.weights(i, j) = static_cast<float>(config.initial_weight_scale * (weights.uniform() + 0.01));
  // Weights and delays come from streams of their own, so each is drawn in its own loop.
  for (Eigen::Index i = 0; i < n_in; ++i) {
    if (config.input_delays == InputDelays::PerSource) {
      model.delays_ms.row(i).setConstant(static_cast<float>(config.max_delay_ms * delays.uniform()));
      continue;
    }
    for (Eigen::Index j = 0; j < n_e; ++j)
      model.delays_ms(i, j) = static_cast<float>(config.max_delay_ms * delays.uniform());
  }
  model.theta_mv.assign(config.excitatory, static_cast<float>(config.exc.theta_init_mv));
  model.assignment.assign(config.excitatory, kUnassigned);
  return model;
}

bool uses_mean_drive(const ExpertConfig& config, Pass pass) {
  return pass != Pass::Train && config.query.mode == QueryMode::MeanDrive;
}

namespace {

// A population's parameters in a mean-drive network. That mode's default step (0.5 ms) equals
// the reference's tau_gi: forward Euler then clears gi at every step, so inhibition lasts one
// step, as the mode's figures were made; the models take a time constant equal to the step only
// when asked to by name (Integration::EulerOrPulse).
template <class Parameters>
Parameters on_query_step(Parameters p) {
  if (p.conductances == models::Integration::Euler) p.conductances = models::Integration::EulerOrPulse;
  return p;
}

}  // namespace

Step presentation_steps(const ExpertConfig& config, Pass pass) {
  if (uses_mean_drive(config, pass)) return TimeGrid(config.query.dt_ms).steps(config.query.stimulus_ms);
  const TimeGrid time(config.dt_ms);
  return time.steps(config.stimulus_ms) + time.steps(config.rest_ms);
}

NetworkSpec expert_spec(const ExpertConfig& config, const ExpertModel& model, Pass pass) {
  if (model.weights.rows() != Eigen::Index(config.inputs) || model.weights.cols() != Eigen::Index(config.excitatory))
    fail_parameter("expert {}: weights are {}x{}, the configuration expects {}x{}", model.block, model.weights.rows(),
                   model.weights.cols(), config.inputs, config.excitatory);
  if (model.theta_mv.size() != config.excitatory)
    fail_parameter("expert {}: {} theta values, the configuration expects {}", model.block, model.theta_mv.size(),
                   config.excitatory);
  const bool mean_drive = uses_mean_drive(config, pass);
  ExpertShape shape = config.shape();
  if (mean_drive) {
    shape.exc = on_query_step(shape.exc);
    shape.inh = on_query_step(shape.inh);
  }
  const PartitionConfig partition{.dt_ms = mean_drive ? config.query.dt_ms : config.dt_ms,
                                  .seed = model.seed,
                                  .key = model.block * 8 + static_cast<std::uint64_t>(pass),
                                  .max_delay_ms = config.max_delay_ms + 1.0,
                                  // The same spikes and weights, faster (PartitionConfig).
                                  .flush_subnormals = true};
  // Record and query passes never learn, but their input synapses keep the rule (learning off):
  // the spikes and the events counted are those of the plastic projection.
  return ensemble::expert_spec(shape, partition, models::Dense{model.weights, model.delays_ms}, model.theta_mv,
                               mean_drive ? ExpertDrive::ExpectedDrive : ExpertDrive::Spikes, !mean_drive);
}

ExpertNetwork::ExpertNetwork(const ExpertConfig& config, const ExpertModel& model, Pass pass)
    : config_(config),
      stimulus_ms_(uses_mean_drive(config, pass) ? config.query.stimulus_ms : config.stimulus_ms),
      rest_ms_(uses_mean_drive(config, pass) ? 0.0 : config.rest_ms),
      partition_(std::make_unique<Partition>(expert_spec(config, model, pass))) {
  if (uses_mean_drive(config, pass)) {  // the expected drive of the rates instead of their spikes
    drive_ = &partition_->population_as<models::RateSource>("input");
  } else {
    input_ = &partition_->population_as<models::PoissonSource>("input");
    plastic_ = &expert_parts(*partition_).plastic;
  }
  exc_ = &partition_->population_as<models::LifCondAdaptive>("exc");
  inh_ = &partition_->population_as<models::LifCond>("inh");
  counts_ = &partition_->monitor_as<SpikeCountMonitor>(kExpertCountMonitor);
  first_spikes_ = &partition_->monitor_as<FirstSpikeMonitor>(kExpertFirstSpikeMonitor);
  rates_.resize(config.inputs);
  constexpr std::size_t kPixels = std::size_t(kPlaceSide) * kPlaceSide;
  if (config.input_gain_rule != InputGain::None && config.input_gain.size() != kPixels)
    fail_parameter("expert: input gain '{}' holds {} values, expected one per pixel ({}); the pipeline computes it "
                   "from the data before the experts are shown anything",
                   to_string(config.input_gain_rule), config.input_gain.size(), kPixels);
  rest(config.initial_rest_ms, pass == Pass::Train);
  if (drive_) {
    settled_exc_ = exc_->state();
    settled_inh_ = inh_->state();
  }
}

MatrixProjection<models::TraceStdp>& ExpertNetwork::plastic() const {
  if (!plastic_) fail_parameter("expert network: a mean-drive network has no plastic input synapses (it cannot learn)");
  return *plastic_;
}

void ExpertNetwork::set_input_rates(std::span<const float> rates) {
  if (drive_)
    drive_->state().set_rates(rates);
  else
    input_->state().set_rates(rates);
}

void ExpertNetwork::rest(double duration_ms, bool learning) {
  if (learning) plastic();
  partition_->set_learning(learning);
  std::fill(rates_.begin(), rates_.end(), 0.f);
  set_input_rates(rates_);
  if (config_.rest_integration == RestIntegration::ClosedForm)
    partition_->run_relaxed(duration_ms);
  else
    partition_->run(duration_ms);
}

std::span<const std::uint32_t> ExpertNetwork::present(const PlaceImage& image, bool learning) {
  if (learning) normalise_weights();
  partition_->set_learning(learning);
  rates_ = input_rates(image, config_);
  counts_->restart();
  first_spikes_->restart(partition_->now());
  if (drive_) {
    // Connections inside the expert have no delay, so no spike of an earlier presentation is
    // still in flight: restoring the neurons restores the whole network.
    exc_->state() = settled_exc_;
    inh_->state() = settled_inh_;
  }
  set_input_rates(rates_);
  // Answering, the expert is one of many shown the same image in turn, and its weights have left
  // the caches since its last answer (training shows one expert image after image).
  if (!learning && plastic_) plastic_->prefetch_weights();
  partition_->run(stimulus_ms_);
  if (rest_ms_ > 0) rest(rest_ms_, learning);
  return counts_->counts();
}

void ExpertNetwork::normalise_weights() { models::normalise_incoming(plastic().matrix(), config_.normalisation_total); }

Eigen::MatrixXf ExpertNetwork::weights() const { return models::dense_weights(plastic().matrix()); }

std::vector<float> ExpertNetwork::theta_mv() const {
  std::vector<float> theta(config_.excitatory);
  for (Index j = 0; j < config_.excitatory; ++j) theta[j] = static_cast<float>(exc_->state().theta(j));
  return theta;
}

void ExpertNetwork::hold_thresholds(const std::vector<bool>& may_fire) {
  release_thresholds();
  constexpr double kOutOfReach = 1e4;  // mV above any membrane potential the model reaches
  auto& state = exc_->state();
  for (Index j = 0; j < config_.excitatory; ++j) {
    if (may_fire[j]) continue;
    held_theta_.emplace_back(j, state.theta_scaled[j]);
    state.set_theta(j, state.theta(j) + kOutOfReach);
  }
}

void ExpertNetwork::release_thresholds() {
  // Theta decays through one factor common to every neuron (theta_gain), and a held neuron cannot
  // fire: its stored value is what it would hold now had it never been held.
  for (const auto& [j, scaled] : held_theta_) exc_->state().theta_scaled[j] = scaled;
  held_theta_.clear();
}

}  // namespace neuroshard::ensemble
