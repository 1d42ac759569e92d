#pragma once
// A trained place-recognition expert as plain data, as the hardware layer receives it:
// inputs -> excitatory (dense, per-synapse delays) -> inhibitory (one-to-one) -> excitatory
// (all but self), with the reference's conductance-based neuron parameters and each excitatory
// neuron's learned threshold offset theta. The place-recognition code fills it from a trained
// expert; hw/ never needs to know how it was trained.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"

namespace neuroshard::hw {

struct ExpertNetwork {
  std::string name = "expert";
  Eigen::MatrixXf input_weights;    // inputs x excitatory, in [0, 1]
  Eigen::MatrixXf input_delays_ms;  // inputs x excitatory, >= 0
  std::vector<float> theta_mv;      // one per excitatory neuron
  models::LifCondAdaptive::Parameters excitatory{};
  models::LifCond::Parameters inhibitory{};
  float excitatory_to_inhibitory = 0;  // added to the inhibitory neuron's g_e
  float inhibitory_to_excitatory = 0;  // added to every other excitatory neuron's g_i
  double dt_ms = 0.1;                       // the step of the reference (float) model

  std::size_t inputs() const { return static_cast<std::size_t>(input_weights.rows()); }
  std::size_t excitatory_size() const { return static_cast<std::size_t>(input_weights.cols()); }
  // Throws ParameterError naming the field (and the expert) when the description is inconsistent.
  void validate() const;
};

// Reads an expert from its spec (ensemble::expert_spec, learning frozen or not): the population
// of models::LifCondAdaptive is the excitatory one, of models::LifCond the inhibitory one; the dense
// projection into the excitatory "ge", the one-to-one excitatory -> inhibitory and the
// all-but-self inhibitory -> excitatory projections give the weights. A spec of another shape is
// refused, naming what is missing.
ExpertNetwork expert_network(const NetworkSpec& spec, std::string name = "expert");

// A stand-in for a trained expert, until trained experts exist: every excitatory neuron's input
// weights follow one of the given prototype patterns (for example images of the places the
// expert knows, one value per input in [0, 1]) plus noise, rescaled so that they sum to
// `weight_sum` as the reference normalises them, and clipped to [0, 1]; delays are U[0, 10) ms
// and theta is U[theta_min, theta_max) mV, as after training.
struct SyntheticExpertOptions {
  std::size_t excitatory = 400;
  double weight_sum = 78.0;
  double noise = 0.1;            // uniform noise amplitude added to the prototype, before rescaling
  double sharpness = 2.0;        // the prototype is raised to this power (learned weights are peaky)
  double max_delay_ms = 10.0;
  double theta_min_mv = 20.0, theta_max_mv = 35.0;
  std::uint64_t seed = 1;
};
// The neuron parameters, the couplings and the step are those of `shape` (a trained expert, or
// the reference's: hw_expert_shape in the tests); its weights, delays and theta are replaced.
ExpertNetwork synthetic_expert(const ExpertNetwork& shape, std::span<const std::vector<float>> prototypes,
                               const SyntheticExpertOptions& options = {});

}  // namespace neuroshard::hw
