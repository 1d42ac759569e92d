#pragma once
// One expert module: a partition holding 784 Poisson inputs -> excitatory (dense, plastic, per-
// synapse delays) <-> inhibitory, as in the reference. The trained state that outlives a
// network (weights, delays, theta, assignment) is an ExpertModel; an ExpertNetwork runs one.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/ensemble/expert_config.hpp"
#include "neuroshard/ensemble/preprocess.hpp"
#include "neuroshard/models/all.hpp"

namespace neuroshard::ensemble {

inline constexpr std::int32_t kUnassigned = -1;

// What a trained expert is. Places are global indices into the protocol's place list.
struct ExpertModel {
  std::size_t block = 0;        // the expert's index in its ensemble (also its random-stream key)
  std::size_t first_place = 0;  // covers places [first_place, first_place + places)
  std::size_t places = 0;
  std::uint64_t seed = 0;
  std::uint64_t config_hash = 0;
  Eigen::MatrixXf weights;    // inputs x excitatory
  Eigen::MatrixXf delays_ms;  // inputs x excitatory
  std::vector<float> theta_mv;            // per excitatory neuron
  std::vector<std::int32_t> assignment;   // per excitatory neuron: place offset in the block, or kUnassigned
};

// Random initial weights and delays, drawn from a stream keyed by (seed, block): the same expert
// gets the same start on any thread, process or machine.
ExpertModel initial_expert(const ExpertConfig& config, std::uint64_t seed, std::size_t block, std::size_t first_place,
                           std::size_t places);

// The random-stream key of one pass of one expert (training, record, query), so that passes are
// independent and reproducible.
enum class Pass : std::uint64_t { Train = 1, Record = 2, Query = 3 };

// The steps of one presentation (stimulus and rest) in a pass: the range of a first-spike step.
Step presentation_steps(const ExpertConfig& config, Pass pass);
// Whether a pass presents its images through the expected input drive (the mean-drive query mode).
bool uses_mean_drive(const ExpertConfig& config, Pass pass);

// The spec of a trained (or initial) expert for one pass: its partition's step and random-stream
// key, its drive, and learning possible in the training pass alone.
NetworkSpec expert_spec(const ExpertConfig& config, const ExpertModel& model, Pass pass);

class ExpertNetwork {
 public:
  // A fresh network (initial membrane state) with the model's weights and theta. Training is
  // always exact; record and query passes follow config.query (QueryMode::MeanDrive: the input
  // is the expected drive of the rates, on the query's own dt; every presentation starts from
  // the state settled after the initial rest and has no rest of its own; it cannot learn).
  ExpertNetwork(const ExpertConfig& config, const ExpertModel& model, Pass pass);

  // One presentation: with learning, the input weights are first normalised; the image drives
  // the inputs for the stimulus time, then the rest time of silence. Returns the excitatory spike
  // counts of the whole presentation (stimulus and the rest after it).
  std::span<const std::uint32_t> present(const PlaceImage& image, bool learning);
  // Of the last presentation: each excitatory neuron's first spike, in steps from its start, or
  // FirstSpikeMonitor::kNoSpike if it did not fire.
  std::span<const Step> first_spikes() const { return first_spikes_->first_spikes(); }
  void rest(double duration_ms, bool learning);

  // Current learned state.
  Eigen::MatrixXf weights() const;
  std::vector<float> theta_mv() const;
  // Holds the thresholds of the neurons not in `may_fire` out of reach for the presentations that
  // follow (none can fire), until release_thresholds() gives every one back its own theta.
  void hold_thresholds(const std::vector<bool>& may_fire);
  void release_thresholds();
  void normalise_weights();

  // Input spikes that reached an excitatory neuron (none in QueryMode::MeanDrive).
  std::uint64_t synaptic_events() const { return plastic_ ? plastic_->events() : 0; }
  const Partition& partition() const { return *partition_; }
  bool mean_drive() const { return drive_ != nullptr; }
  // Input spikes reach the neurons as whole rows (InputDelays::PerSource), not synapse by synapse.
  bool delivers_whole_rows() const { return plastic_ && plastic_->delivers_whole_rows(); }

 private:
  void set_input_rates(std::span<const float> rates);
  MatrixProjection<models::TraceStdp>& plastic() const;

  const ExpertConfig& config_;
  double stimulus_ms_, rest_ms_;  // of one presentation
  std::unique_ptr<Partition> partition_;
  Population<models::PoissonSource>* input_ = nullptr;   // exact mode
  Population<models::RateSource>* drive_ = nullptr;      // mean-drive mode
  Population<models::LifCondAdaptive>* exc_;
  Population<models::LifCond>* inh_;
  MatrixProjection<models::TraceStdp>* plastic_ = nullptr;  // exact mode
  std::vector<std::pair<Index, float>> held_theta_;  // neurons held by hold_thresholds, their stored theta
  models::LifCondAdaptive::State settled_exc_;              // mean-drive mode: where each presentation starts
  models::LifCond::State settled_inh_;
  SpikeCountMonitor* counts_;
  FirstSpikeMonitor* first_spikes_;
  std::vector<float> rates_;
};

}  // namespace neuroshard::ensemble
