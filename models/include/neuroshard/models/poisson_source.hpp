#pragma once
// Poisson spike sources with piecewise-constant rates (rate coding of an image). On every step a
// source fires with probability rate * dt, as in Brian2's PoissonGroup; instead of one random
// number per source per step, the gap to the next spike is drawn from the matching geometric
// distribution (same law, ~1 draw per spike). Changing the rates redraws every gap, which is exact
// because the process is memoryless.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <queue>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "neuroshard/core/neuron_model.hpp"
#include "neuroshard/models/input_rates.hpp"

namespace neuroshard::models {

struct PoissonSource {
  static constexpr std::string_view name = "poisson_source";
  static constexpr std::array<std::string_view, 0> ports{};
  static constexpr std::array<std::string_view, 1> variables{"rate_hz"};

  struct Parameters {
    double initial_rate_hz = 0;
  };
  struct Constants {
    double dt_s;
  };

  using Pending = std::pair<Step, Index>;  // (step of the next spike, source)

  // The next spike of every source with a non-zero rate, by step: the sources due within
  // kHorizon steps are kept in per-step lists of a ring (no ordering work per spike); the few
  // due later wait in a heap and move to the ring as their step comes near.
  static constexpr std::size_t kHorizon = 4096;  // a power of two
  static constexpr Index kNone = UINT32_MAX;

  struct State {
    std::vector<float> rate_hz;
    std::vector<double> log_keep;  // per source, log1p(-rate * dt) of the current rates (0 < rate * dt < 1)
    std::vector<Index> due_first = std::vector<Index>(kHorizon, kNone);  // per ring slot: a source due then
    std::vector<Index> due_next;  // per source: the next source due at the same step
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> later;
    bool redraw = true;

    void set_rates(std::span<const float> rates) {
      assign_rates(rate_hz, rates, "poisson");
      redraw = true;
    }
    void set_all(float rate) {
      assign_all_rates(rate_hz, rate, "poisson");
      redraw = true;
    }
  };

  // The phase functions are compiled into the library (models/src/poisson_source.cpp), so that
  // the random draws and their arithmetic are the library build's whatever the flags of the
  // program using them.
  static Constants derive(const Parameters& p, double dt);
  static State initial_state(const Parameters& p, std::size_t n);
  static void integrate(State&, const Constants&, const StepContext&) {}
  // Fires the sources due now, in increasing source order (the order in which their next gaps
  // are drawn, so the random stream is consumed the same way whatever the bookkeeping).
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes);
  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  // Quiet while every rate is zero: no spike is then due (the last change of rates, which set
  // them to zero, cleared or will clear every pending one).
  static bool quiet(const State& s, const Constants& c, const StepContext& ctx, Step steps);
  static void relax(State& s, const Constants& c, const StepContext& ctx, Step steps);

  static float* port(State&, std::size_t) { return nullptr; }
  static double read(const State& s, std::size_t, Index i) { return s.rate_hz[i]; }

 private:
  // Forgets every pending spike, as a change of rates requires before the gaps are redrawn.
  static void clear_pending(State& s);
  static void schedule(State& s, const Constants& c, const StepContext& ctx, Index i, Step from);
  // Into the ring slot of `step`, which holds only sources due at that step (step - now < kHorizon).
  static void enter(State& s, Step step, Index i);
};

static_assert(RelaxableModel<PoissonSource>);

}  // namespace neuroshard::models
