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

ExpertNetwork::ExpertNetwork(const ExpertConfig& config, const ExpertModel& model, Pass pass)
    : config_(config),
      stimulus_ms_(uses_mean_drive(config, pass) ? config.query.stimulus_ms : config.stimulus_ms),
      rest_ms_(uses_mean_drive(config, pass) ? 0.0 : config.rest_ms),
      partition_(std::make_unique<Partition>(
          PartitionConfig{.dt_ms = uses_mean_drive(config, pass) ? config.query.dt_ms : config.dt_ms,
                          .seed = model.seed,
                          .key = model.block * 8 + static_cast<std::uint64_t>(pass),
                          .max_delay_ms = config.max_delay_ms + 1.0,
                          // The same spikes and weights, faster (PartitionConfig).
                          .flush_subnormals = true})) {
  if (model.weights.rows() != Eigen::Index(config.inputs) || model.weights.cols() != Eigen::Index(config.excitatory))
    fail_parameter("expert {}: weights are {}x{}, the configuration expects {}x{}", model.block, model.weights.rows(),
                   model.weights.cols(), config.inputs, config.excitatory);
  if (model.theta_mv.size() != config.excitatory)
    fail_parameter("expert {}: {} theta values, the configuration expects {}", model.block, model.theta_mv.size(),
                   config.excitatory);
  if (uses_mean_drive(config, pass))  // the expected drive of the rates instead of their spikes
    drive_ = &partition_->add_population<models::RateSource>("input", config.inputs);
  else
    input_ = &partition_->add_population<models::PoissonSource>("input", config.inputs);
  const bool mean_drive = uses_mean_drive(config, pass);
  exc_ = &partition_->add_population<models::LifCondAdaptive>("exc", config.excitatory,
                                                              mean_drive ? on_query_step(config.exc) : config.exc);
  inh_ = &partition_->add_population<models::LifCond>("inh", config.excitatory,
                                                      mean_drive ? on_query_step(config.inh) : config.inh);
  if (drive_)
    partition_->connect(*drive_, *exc_, "ge", models::ExpectedDrive{model.weights});
  else
    plastic_ = &partition_->connect(*input_, *exc_, "ge", models::Dense{model.weights, model.delays_ms},
                                    models::TraceStdp{config.stdp});
  partition_->connect(*exc_, *inh_, "ge", models::OneToOne{config.w_exc_to_inh});
  partition_->connect(*inh_, *exc_, "gi", models::AllToAllButSelf{config.w_inh_to_exc});
  counts_ = &partition_->monitor_spike_counts(*exc_);
  first_spikes_ = &partition_->monitor_first_spikes(*exc_);
  for (Index j = 0; j < config.excitatory; ++j) exc_->state().set_theta(j, model.theta_mv[j]);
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
