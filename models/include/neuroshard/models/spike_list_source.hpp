#pragma once
// Sources that fire at given times (Brian2's SpikeGeneratorGroup): for reproducible inputs,
// tests and replaying recorded spike trains. Times are rounded to the nearest step.
#include <algorithm>
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/monitor.hpp"
#include "neuroshard/core/neuron_model.hpp"

namespace neuroshard::models {

struct SpikeListSource {
  static constexpr std::string_view name = "spike_list_source";
  static constexpr std::array<std::string_view, 0> ports{};
  static constexpr std::array<std::string_view, 0> variables{};

  struct Spike {
    double time_ms;
    Index source;
  };
  struct Parameters {
    std::vector<Spike> spikes;
  };
  struct Constants {
    std::vector<SpikeEvent> events;  // sorted by (step, source)
  };
  struct State {
    std::size_t next = 0;
  };

  // Compiled into the library (models/src/spike_list_source.cpp).
  static Constants derive(const Parameters& p, double dt);
  static State initial_state(const Parameters& p, std::size_t n);
  static void integrate(State&, const Constants&, const StepContext&) {}
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes);
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State&, std::size_t) { return nullptr; }
  static double read(const State&, std::size_t, Index) { return 0.0; }
};

static_assert(NeuronModel<SpikeListSource>);

}  // namespace neuroshard::models
