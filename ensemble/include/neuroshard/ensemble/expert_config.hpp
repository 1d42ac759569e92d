#pragma once
// Everything that defines one expert module: its network, its training schedule and the named
// variants that depart from the reference. Every expert of an ensemble shares one ExpertConfig;
// its hash is stored with every trained expert so that a model never meets the wrong config.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/ensemble/preprocess.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"
#include "neuroshard/models/trace_stdp.hpp"

namespace neuroshard::ensemble {

// What each neuron's threshold offset is while the expert answers queries.
enum class ThetaAtTest {
  Learned,  // the reference: every neuron keeps its own learned theta
  Mean,     // every neuron gets the expert's mean theta (removes the low-theta "hub" neurons)
  Uniform,  // every neuron of every expert gets one configured theta, so that the experts' answers
            // compare on their drive alone, not on how high each expert's thresholds grew
};

// What each neuron's input weights are while the expert answers queries.
enum class WeightsAtTest {
  Learned,       // the reference: the trained weights
  Standardised,  // each neuron's weights centred, scaled to unit length and lifted by one offset common
                 // to every neuron of every expert (3 / sqrt(inputs), negative remainders cut to 0),
                 // then scaled so that they sum to the normalisation total: a neuron's drive w.x then
                 // ranks the neurons as the correlation of its weights with the input does, instead
                 // of favouring neurons whose weights are spread evenly
};

// The per-input gain on the Poisson rates (a training-time variant: the experts learn what it shows).
enum class InputGain {
  None,        // the reference: rate = pixel / intensity
  Calibrated,  // pixels stable between the traverses on the calibration block weigh more (input_gain.hpp)
};

// How a pre-processed image becomes input rates (a training-time variant: the network's inputs).
enum class InputCoding {
  Intensity,  // the reference: one input per pixel, rate = pixel / intensity
  OnOff,      // two inputs per pixel, as retinal on and off cells: the pixel's distance above and below
              // mid-grey, each scaled to the full 0..255 range (on = 2 max(p - 127.5, 0), off =
              // 2 max(127.5 - p, 0)), so that a neuron's drive w.x rewards dark pixels where its
              // place is dark as well as bright ones where it is bright
};

// How training decides which neurons learn which place (a training-time variant).
enum class TrainingRule {
  Unsupervised,   // the reference: neurons compete freely; each is assigned afterwards to the place it
                  // fired for most in the last assignment epochs
  PlaceLabelled,  // neuron j belongs to place j mod places from the start; while a place is shown only
                  // its own neurons can fire (the others' thresholds are held out of reach), so they
                  // compete among themselves and every place gets excitatory/places neurons
};

// How the input synapses' delays are drawn (a training-time variant: part of the network).
enum class InputDelays {
  PerSynapse,  // the reference: every input synapse its own delay U[0, max_delay_ms)
  PerSource,   // one delay U[0, max_delay_ms) per input, shared by its synapses onto every neuron:
               // each input spike then reaches all neurons at once, delivered as one whole row
};

// How the rests between presentations are simulated (training and answers alike).
enum class RestIntegration {
  Stepped,     // the reference: step by step
  ClosedForm,  // step by step until the network is quiet (no spike in flight, conductances
               // negligible, no neuron able to fire), then the rest of it at once in closed form
               // (Partition::run_relaxed)
};

// How an expert is simulated while it answers (record and query passes; training is always exact).
enum class QueryMode {
  Exact,      // the reference: Poisson input spikes through delayed synapses, dt and schedule of training
  MeanDrive,  // each input's spike train replaced by its expected conductance drive (no input
              // spikes, no delays), on its own coarser step and shorter schedule
};

// MeanDrive presentations have no rest: each starts from the state the network settled in after
// its initial rest, so an answer does not depend on the queries shown before it.
struct QuerySchedule {
  QueryMode mode = QueryMode::Exact;
  // Used by MeanDrive only.
  double dt_ms = 0.5;
  double stimulus_ms = 200;
};

struct ExpertConfig {
  std::size_t inputs = 784;  // pixels, twice that with InputCoding::OnOff
  InputCoding input_coding = InputCoding::Intensity;
  std::size_t excitatory = 400;  // and as many inhibitory neurons
  double dt_ms = 0.1;
  models::LifCondAdaptive::Parameters exc{};
  models::LifCond::Parameters inh{};
  models::TraceStdp::Parameters stdp{};
  float w_exc_to_inh = ExpertShape{}.w_exc_to_inh;
  float w_inh_to_exc = ExpertShape{}.w_inh_to_exc;
  double initial_weight_scale = 0.3;  // w0 = scale * (U[0,1) + 0.01)
  double max_delay_ms = 10.0;         // input delays U[0, max)
  InputDelays input_delays = InputDelays::PerSynapse;

  // Schedule of one presentation and of training.
  double stimulus_ms = 350;
  double rest_ms = 150;
  double initial_rest_ms = 500;
  RestIntegration rest_integration = RestIntegration::Stepped;
  double intensity = 4.0;  // rate = pixel / intensity Hz
  // Per-input gain, rate = pixel / intensity x gain. The rule is part of the training hash; its
  // values are a function of the protocol's data, set by the pipeline before anything is shown
  // (InputGain::Calibrated: from the calibration block, input_gain.hpp).
  InputGain input_gain_rule = InputGain::None;
  double input_gain_power = 1.0;  // InputGain::Calibrated: gain_i proportional to (1 / d_i)^power
  double input_gain_max = 0.0;    // InputGain::Calibrated: gains bounded to [1 / max, max]; 0: unbounded
  std::vector<float> input_gain;  // one per pixel (the inputs of a pixel share it); empty with InputGain::None
  TrainingRule training_rule = TrainingRule::Unsupervised;
  int epochs = 60;
  int assignment_epochs = 5;
  double normalisation_total = 78.0;

  // Test-time variants (defaults reproduce the reference implementation). They transform a
  // trained expert before it answers, so the same trained experts serve every variant.
  bool renormalise_after_training = false;  // rescale each neuron's input weights to the total once more
  ThetaAtTest theta_at_test = ThetaAtTest::Learned;
  WeightsAtTest weights_at_test = WeightsAtTest::Learned;
  double theta_test_mv = 0;  // the one theta of ThetaAtTest::Uniform
  QuerySchedule query{};

  // The network's part of the configuration (expert_spec).
  ExpertShape shape() const { return {inputs, excitatory, exc, inh, stdp, w_exc_to_inh, w_inh_to_exc}; }

  // Stable hashes (FNV-1a over a canonical text form): of what shapes training (stored in every
  // trained expert), and of everything (stored with recorded spike counts).
  std::uint64_t training_hash() const;
  std::uint64_t hash() const;
  std::string describe_training() const;
  std::string describe() const;
};

// The Poisson rate (Hz) of every input for an image: rates_hz at the configured intensity (on
// and off inputs with InputCoding::OnOff), times each pixel's gain when the configuration has one.
std::vector<float> input_rates(const PlaceImage& image, const ExpertConfig& config);

std::string_view to_string(ThetaAtTest value);
std::string_view to_string(InputGain value);
std::string_view to_string(QueryMode value);
std::string_view to_string(InputDelays value);
std::string_view to_string(InputCoding value);
std::string_view to_string(WeightsAtTest value);
std::string_view to_string(TrainingRule value);
std::string_view to_string(RestIntegration value);

}  // namespace neuroshard::ensemble
