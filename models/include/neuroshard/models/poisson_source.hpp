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

  // Fires the sources due now, in increasing source order (the order in which their next gaps
  // are drawn, so the random stream is consumed the same way whatever the bookkeeping).
  static void threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes) {
    if (s.redraw) {
      clear_pending(s);
      for (Index i = 0; i < s.rate_hz.size(); ++i) {
        const double p = s.rate_hz[i] * c.dt_s;
        s.log_keep[i] = p > 0.0 && p < 1.0 ? std::log1p(-p) : 0.0;  // once per rate, not once per draw
        schedule(s, c, ctx, i, ctx.step);
      }
    }
    while (!s.later.empty() && s.later.top().first < ctx.step + static_cast<Step>(kHorizon)) {
      const auto [step, i] = s.later.top();
      s.later.pop();
      enter(s, step, i);
    }
    Index& first = s.due_first[static_cast<std::size_t>(ctx.step) & (kHorizon - 1)];
    const std::size_t begin = spikes.size();
    for (Index i = first; i != kNone; i = s.due_next[i]) spikes.push_back(i);
    first = kNone;
    std::sort(spikes.begin() + static_cast<std::ptrdiff_t>(begin), spikes.end());
    for (std::size_t n = begin; n < spikes.size(); ++n) schedule(s, c, ctx, spikes[n], ctx.step + 1);
  }

  static void reset(State&, const Constants&, const StepContext&, std::span<const Index>) {}

  // Quiet while every rate is zero: no spike is then due (the last change of rates, which set
  // them to zero, cleared or will clear every pending one).
  static bool quiet(const State& s, const Constants&, const StepContext&, Step) {
    return std::all_of(s.rate_hz.begin(), s.rate_hz.end(), [](float r) { return r == 0.f; });
  }
  static void relax(State& s, const Constants&, const StepContext&, Step) {
    if (s.redraw) clear_pending(s);  // the redraw at zero rates would schedule nothing
  }

  static float* port(State&, std::size_t) { return nullptr; }
  static double read(const State& s, std::size_t, Index i) { return s.rate_hz[i]; }

 private:
  // Forgets every pending spike, as a change of rates requires before the gaps are redrawn.
  static void clear_pending(State& s) {
    s.log_keep.resize(s.rate_hz.size());
    std::fill(s.due_first.begin(), s.due_first.end(), kNone);
    s.due_next.assign(s.rate_hz.size(), kNone);
    s.later = {};
    s.redraw = false;
  }
  static void schedule(State& s, const Constants& c, const StepContext& ctx, Index i, Step from) {
    const double p = s.rate_hz[i] * c.dt_s;
    if (!(p > 0.0)) return;
    const Step step = from + (p >= 1.0 ? 0 : ctx.rng->geometric_with_log_keep(s.log_keep[i]));
    if (step < ctx.step + static_cast<Step>(kHorizon))
      enter(s, step, i);
    else
      s.later.emplace(step, i);
  }
  // Into the ring slot of `step`, which holds only sources due at that step (step - now < kHorizon).
  static void enter(State& s, Step step, Index i) {
    Index& first = s.due_first[static_cast<std::size_t>(step) & (kHorizon - 1)];
    s.due_next[i] = first;
    first = i;
  }
};

static_assert(RelaxableModel<PoissonSource>);

}  // namespace neuroshard::models
