// The Poisson sources' phase functions, compiled with the library's flags.
#include "neuroshard/models/poisson_source.hpp"

#include <algorithm>
#include <cmath>

namespace neuroshard::models {

void PoissonSource::clear_pending(State& s) {
  s.log_keep.resize(s.rate_hz.size());
  std::fill(s.due_first.begin(), s.due_first.end(), kNone);
  s.due_next.assign(s.rate_hz.size(), kNone);
  s.later = {};
  s.redraw = false;
}

void PoissonSource::enter(State& s, Step step, Index i) {
  Index& first = s.due_first[static_cast<std::size_t>(step) & (kHorizon - 1)];
  s.due_next[i] = first;
  first = i;
}

void PoissonSource::schedule(State& s, const Constants& c, const StepContext& ctx, Index i, Step from) {
  const double p = s.rate_hz[i] * c.dt_s;
  if (!(p > 0.0)) return;
  const Step step = from + (p >= 1.0 ? 0 : ctx.rng->geometric_with_log_keep(s.log_keep[i]));
  if (step < ctx.step + static_cast<Step>(kHorizon))
    enter(s, step, i);
  else
    s.later.emplace(step, i);
}

PoissonSource::Constants PoissonSource::derive(const Parameters& p, double dt) {
  require_non_negative("initial_rate_hz", p.initial_rate_hz);
  return {dt * 1e-3};
}

PoissonSource::State PoissonSource::initial_state(const Parameters& p, std::size_t n) {
  State s;
  s.rate_hz.assign(n, float(p.initial_rate_hz));
  return s;
}

void PoissonSource::threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes) {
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

bool PoissonSource::quiet(const State& s, const Constants&, const StepContext&, Step) {
  return std::all_of(s.rate_hz.begin(), s.rate_hz.end(), [](float r) { return r == 0.f; });
}

void PoissonSource::relax(State& s, const Constants&, const StepContext&, Step) {
  if (s.redraw) clear_pending(s);  // the redraw at zero rates would schedule nothing
}

}  // namespace neuroshard::models
