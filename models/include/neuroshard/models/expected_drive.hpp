#pragma once
// The mean-field stand-in for rate-coded input: a RateSource holds a rate per input and never
// fires; an ExpectedDrive projection adds to its targets, on every step, what the Poisson spike
// trains of those rates would deliver on average (sum over inputs of weight * rate * dt). With a
// forward-Euler conductance this gives the target the mean conductance of the spiking input
// (sum of weight * rate * tau) without simulating one input spike, which is what makes a
// fast, noise-free query mode possible. Delays are dropped: they only shift the onset.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/core/partition.hpp"

namespace neuroshard::models {

struct RateSource {
  static constexpr std::string_view name = "rate_source";
  static constexpr std::array<std::string_view, 0> ports{};
  static constexpr std::array<std::string_view, 1> variables{"rate_hz"};

  struct Parameters {};
  struct Constants {};
  struct State {
    std::vector<float> rate_hz;
    std::uint64_t version = 0;  // bumped on every change, so that drives know when to recompute

    void set_rates(std::span<const float> rates);
    void set_all(float rate);
  };

  static Constants derive(const Parameters&, double) { return {}; }
  static State initial_state(const Parameters&, std::size_t n) { return {std::vector<float>(n, 0.f), 0}; }
  static void integrate(State&, const Constants&, const StepContext&) {}
  static void threshold(State&, const Constants&, const StepContext&, std::vector<Index>&) {}
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State&, std::size_t) { return nullptr; }
  static double read(const State& s, std::size_t, Index i) { return s.rate_hz[i]; }
};

static_assert(NeuronModel<RateSource>);

// From a RateSource population through dense weights (sources x targets).
struct ExpectedDrive {
  Eigen::MatrixXf weights;
  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

}  // namespace neuroshard::models
