#pragma once
// Poisson spike sources with piecewise-constant rates (rate coding of an image). On every step a
// source fires with probability rate * dt, as in Brian2's PoissonGroup; instead of one random
// number per source per step, the gap to the next spike is drawn from the matching geometric
// distribution (same law, ~1 draw per spike). Changing the rates redraws every gap, which is exact
// because the process is memoryless.
#include <array>
#include <functional>
#include <queue>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "neuroshard/core/neuron_model.hpp"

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

  struct State {
    std::vector<float> rate_hz;
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> pending;
    bool redraw = true;

    void set_rates(std::span<const float> rates) {
      if (rates.size() != rate_hz.size())
        fail_parameter("poisson rates: got {} values, expected {} (one per source)", rates.size(), rate_hz.size());
      for (float r : rates)
        if (!(r >= 0.f)) fail_parameter("poisson rate must be >= 0 Hz, got {}", r);
      rate_hz.assign(rates.begin(), rates.end());
      redraw = true;
    }
    void set_all(float rate) {
      std::fill(rate_hz.begin(), rate_hz.end(), rate);
      redraw = true;
    }
  };

  static Constants derive(const Parameters& p, double dt) {
    require_non_negative("initial_rate_hz", p.initial_rate_hz);
    return {dt * 1e-3};
  }
  static State initial_state(const Parameters& p, std::size_t n) {
    State s;
    s.rate_hz.assign(n, float(p.initial_rate_hz));
    return s;
  }

  static void integrate(State&, const Constants&, const StepContext&) {}

  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes) {
    if (s.redraw) {
      s.pending = {};
      for (Index i = 0; i < s.rate_hz.size(); ++i) schedule(s, c, ctx, i, ctx.step);
      s.redraw = false;
    }
    while (!s.pending.empty() && s.pending.top().first == ctx.step) {
      const Index i = s.pending.top().second;
      s.pending.pop();
      spikes.push_back(i);
      schedule(s, c, ctx, i, ctx.step + 1);
    }
  }

  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}
  static float* port(State&, std::size_t) { return nullptr; }
  static double read(const State& s, std::size_t, Index i) { return s.rate_hz[i]; }

 private:
  static void schedule(State& s, const Constants& c, const StepContext& ctx, Index i, Step from) {
    const double p = s.rate_hz[i] * c.dt_s;
    if (p > 0.0) s.pending.emplace(from + ctx.rng->geometric(p), i);
  }
};

static_assert(NeuronModel<PoissonSource>);

}  // namespace neuroshard::models
