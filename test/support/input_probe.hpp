#pragma once
// A test neuron model: it never fires and its port "in" is cleared at the start of every step, so
// the value monitored after step s is exactly what projections delivered during step s.
#include <algorithm>
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/neuron_model.hpp"

namespace neuroshard::test_support {

struct InputProbe {
  static constexpr std::string_view name = "input_probe";
  static constexpr std::array<std::string_view, 1> ports{"in"};
  static constexpr std::array<std::string_view, 1> variables{"in"};
  struct Parameters {};
  struct Constants {};
  struct State {
    std::vector<float> in;
  };
  static Constants derive(const Parameters&, double) { return {}; }
  static State initial_state(const Parameters&, std::size_t n) { return {std::vector<float>(n, 0.f)}; }
  static void integrate(State& s, const Constants&, const StepContext&) { std::fill(s.in.begin(), s.in.end(), 0.f); }
  static void threshold(State&, const Constants&, const StepContext&, std::vector<Index>&) {}
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State& s, std::size_t) { return s.in.data(); }
  static double read(const State& s, std::size_t, Index i) { return s.in[i]; }
};
static_assert(NeuronModel<InputProbe>);

}  // namespace neuroshard::test_support
