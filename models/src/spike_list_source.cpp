// The spike-list sources' phase functions, compiled with the library's flags.
#include "neuroshard/models/spike_list_source.hpp"

#include <algorithm>
#include <cmath>

namespace neuroshard::models {

SpikeListSource::Constants SpikeListSource::derive(const Parameters& p, double dt) {
  Constants c;
  for (const Spike& s : p.spikes) {
    require_non_negative("spike time_ms", s.time_ms);
    c.events.push_back({static_cast<Step>(std::llround(s.time_ms / dt)), s.source});
  }
  std::sort(c.events.begin(), c.events.end(),
            [](auto& a, auto& b) { return a.step != b.step ? a.step < b.step : a.neuron < b.neuron; });
  return c;
}

SpikeListSource::State SpikeListSource::initial_state(const Parameters& p, std::size_t n) {
  for (const Spike& s : p.spikes)
    if (s.source >= n) fail_parameter("spike source index {} out of range, expected < {}", s.source, n);
  return {};
}

void SpikeListSource::threshold(State& s, const Constants& c, const StepContext& ctx, std::vector<Index>& spikes) {
  while (s.next < c.events.size() && c.events[s.next].step <= ctx.step) {
    if (c.events[s.next].step == ctx.step &&
        (spikes.empty() || spikes.back() != c.events[s.next].neuron))  // one spike per source per step
      spikes.push_back(c.events[s.next].neuron);
    ++s.next;
  }
}

}  // namespace neuroshard::models
