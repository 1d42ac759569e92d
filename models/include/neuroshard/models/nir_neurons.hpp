#pragma once
// Neuron models with the conventions NIR graphs are run by (docs/nir.md): NIR's LIF, IF, CubaLIF
// and LI equations advanced by explicit forward Euler in double precision, a spike when the new v
// is strictly above v_threshold, v set to v_reset on a spike, v and I starting at 0. Every
// parameter is an array of one value per neuron, in the graph's own units: times in `time_unit_ms`
// (NIR files written by the common exporters use seconds, the default). `bias` is a constant
// input added every step (an Affine node's bias). The input u of a step is what projections added
// into the port "u" plus the bias; the same step's u acts on v (LIF, IF, LI) or on I, and I of the
// step's start on v (CubaLIF), exactly as NIR's own numpy reference does.
// NirReadout is a graph's Output node: each step it holds the input it was given.
// NirConstantSource fires every step: an Affine bias that starts late is a projection from one.
#include <array>
#include <utility>
#include <span>
#include <string_view>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/neuron_model.hpp"

namespace neuroshard::models {

namespace nir_detail {
// Per-neuron factors and the membrane state the spiking models share.
struct Firing {
  std::vector<double> v_threshold, v_reset;
};
struct Membrane {
  AlignedVector<double> v;
  AlignedVector<float> input;
};
Membrane initial_membrane(std::size_t parameter_size, std::size_t n);
void collect_spikes(const Membrane& s, const Firing& f, std::vector<Index>& spikes);
void reset_spiked(Membrane& s, const Firing& f, std::span<const Index> spiked);

// The phase functions the membrane models share: they differ in their integration alone.
struct MembraneModel {
  static float* port(Membrane& s, std::size_t) { return s.input.data(); }
  static double read(const Membrane& s, std::size_t, Index i) { return s.v[i]; }
};
struct SpikingMembraneModel : MembraneModel {
  template <class State, class Constants>
  static void threshold(State& s, const Constants& c, const StepContext&, std::vector<Index>& spikes) {
    collect_spikes(s, c.firing, spikes);
  }
  template <class State, class Constants>
  static void reset(State& s, const Constants& c, const StepContext&, std::span<const Index> spiked) {
    reset_spiked(s, c.firing, spiked);
  }
};
}  // namespace nir_detail

struct NirLif : nir_detail::SpikingMembraneModel {
  static constexpr std::string_view name = "nir_lif";
  static constexpr std::array<std::string_view, 1> ports{"u"};
  static constexpr std::array<std::string_view, 1> variables{"v"};
  struct Parameters {
    std::vector<double> tau, r, v_leak, v_threshold, v_reset{}, bias{};  // v_reset, bias: 0 if empty
    double time_unit_ms = 1000;
  };
  struct Constants {
    std::vector<double> dt_over_tau, r, v_leak, bias;
    nir_detail::Firing firing;
  };
  using State = nir_detail::Membrane;

  static Constants derive(const Parameters& p, double dt_ms);
  static State initial_state(const Parameters& p, std::size_t n) { return nir_detail::initial_membrane(p.r.size(), n); }
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
};

struct NirIf : nir_detail::SpikingMembraneModel {
  static constexpr std::string_view name = "nir_if";
  static constexpr std::array<std::string_view, 1> ports{"u"};
  static constexpr std::array<std::string_view, 1> variables{"v"};
  struct Parameters {
    std::vector<double> r, v_threshold, v_reset{}, bias{};
    double time_unit_ms = 1000;
  };
  struct Constants {
    std::vector<double> dt_r, bias;  // dt * R: v += dt R u, in NIR's order of operations
    nir_detail::Firing firing;
  };
  using State = nir_detail::Membrane;

  static Constants derive(const Parameters& p, double dt_ms);
  static State initial_state(const Parameters& p, std::size_t n) { return nir_detail::initial_membrane(p.r.size(), n); }
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
};

struct NirCubaLif : nir_detail::SpikingMembraneModel {
  static constexpr std::string_view name = "nir_cuba_lif";
  static constexpr std::array<std::string_view, 1> ports{"u"};
  static constexpr std::array<std::string_view, 2> variables{"v", "i"};
  struct Parameters {
    std::vector<double> tau_syn, tau_mem, r, v_leak, v_threshold, w_in, v_reset{}, bias{};
    double time_unit_ms = 1000;
  };
  struct Constants {
    std::vector<double> dt_over_tau_syn, dt_over_tau_mem, r, v_leak, w_in, bias;
    nir_detail::Firing firing;
  };
  struct State : nir_detail::Membrane {
    AlignedVector<double> i;
  };

  static Constants derive(const Parameters& p, double dt_ms);
  static State initial_state(const Parameters& p, std::size_t n);
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
  static double read(const State& s, std::size_t variable, Index i) { return variable == 0 ? s.v[i] : s.i[i]; }
};

// Non-spiking: its output is v after the step, which only an Output can take (docs/nir.md).
struct NirLi : nir_detail::MembraneModel {
  static constexpr std::string_view name = "nir_li";
  static constexpr std::array<std::string_view, 1> ports{"u"};
  static constexpr std::array<std::string_view, 1> variables{"v"};
  struct Parameters {
    std::vector<double> tau, r, v_leak, bias{};
    double time_unit_ms = 1000;
  };
  struct Constants {
    std::vector<double> dt_over_tau, r, v_leak, bias;
  };
  using State = nir_detail::Membrane;

  static Constants derive(const Parameters& p, double dt_ms);
  static State initial_state(const Parameters& p, std::size_t n) { return nir_detail::initial_membrane(p.r.size(), n); }
  static void integrate(State& s, const Constants& c, const StepContext& ctx);
  static void threshold(State&, const Constants&, const StepContext&, std::vector<Index>&) {}
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
};

// An Output node: "u" is the input of the step (the sum of everything projected into it).
struct NirReadout {
  static constexpr std::string_view name = "nir_output";
  static constexpr std::array<std::string_view, 1> ports{"u"};
  static constexpr std::array<std::string_view, 1> variables{"u"};
  struct Parameters {};
  struct Constants {};
  struct State {
    AlignedVector<float> input, u;
  };
  static Constants derive(const Parameters&, double) { return {}; }
  static State initial_state(const Parameters&, std::size_t n) { return {AlignedVector<float>(n, 0.f), AlignedVector<float>(n, 0.f)}; }
  static void integrate(State& s, const Constants&, const StepContext&) {
    for (std::size_t k = 0; k < s.u.size(); ++k) s.u[k] = std::exchange(s.input[k], 0.f);
  }
  static void threshold(State&, const Constants&, const StepContext&, std::vector<Index>&) {}
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State& s, std::size_t) { return s.input.data(); }
  static double read(const State& s, std::size_t, Index i) { return s.u[i]; }
};

// Every neuron fires at every step: the source of an Affine node's bias that reaches its target
// late (through a Delay or an edge that closes a cycle), from the step it arrives on.
struct NirConstantSource {
  static constexpr std::string_view name = "nir_constant_source";
  static constexpr std::array<std::string_view, 0> ports{};
  static constexpr std::array<std::string_view, 0> variables{};
  struct Parameters {};
  struct Constants {};
  struct State {
    std::size_t size = 0;
  };
  static Constants derive(const Parameters&, double) { return {}; }
  static State initial_state(const Parameters&, std::size_t n) { return {n}; }
  static void integrate(State&, const Constants&, const StepContext&) {}
  static void threshold(State& s, const Constants&, const StepContext&, std::vector<Index>& spikes) {
    for (std::size_t k = 0; k < s.size; ++k) spikes.push_back(static_cast<Index>(k));
  }
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State&, std::size_t) { return nullptr; }
  static double read(const State&, std::size_t, Index) { return 0.0; }
};

static_assert(NeuronModel<NirLif> && NeuronModel<NirIf> && NeuronModel<NirCubaLif> && NeuronModel<NirLi> &&
              NeuronModel<NirReadout> && NeuronModel<NirConstantSource>);

}  // namespace neuroshard::models
