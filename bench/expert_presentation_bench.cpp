// One reference expert presented one real Nordland image (350 ms image + 150 ms rest, dt 0.1 ms)
// on one core, with STDP on (training) and off (test), and trained on a block of 25 images. A
// synaptic event is one input spike reaching one excitatory neuron (the 784 x 400 plastic
// projection); the recurrent E->I and I->E deliveries are reported separately as recurrent_events.
#include <benchmark/benchmark.h>

#include <cmath>

#include "reference_expert_network.hpp"

namespace {

// Presents `images` in turn, one per iteration (a single image: the same one every time).
void present(benchmark::State& state, bool learning, const std::vector<std::vector<float>>& images,
             const neuroshard::bench::ReferenceExpertOptions& options = {}) {
  using namespace neuroshard;
  const double dt_ms = options.dt_ms;
  bench::ReferenceExpert expert(options);
  for (int warm = 0; warm < 3; ++warm) expert.present(images[0], true);  // past the synchronous first image
  const std::uint64_t plastic0 = expert.plastic.events(), all0 = expert.partition.synaptic_events();
  std::uint64_t spikes = 0;
  std::size_t next = 0;
  for (auto _ : state) {
    expert.counts.restart();
    expert.present(images[next], learning);
    next = next + 1 == images.size() ? 0 : next + 1;
    spikes += expert.counts.total();
  }
  const double n = static_cast<double>(state.iterations());
  const double events = static_cast<double>(expert.plastic.events() - plastic0);
  state.counters["events_per_presentation"] = events / n;
  state.counters["recurrent_events"] = (expert.partition.synaptic_events() - all0 - events) / n;
  state.counters["exc_spikes"] = spikes / n;
  state.counters["events_per_s"] = benchmark::Counter(events, benchmark::Counter::kIsRate);
  state.counters["ns_per_event"] =
      benchmark::Counter(events * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  const double steps = std::round(500.0 / dt_ms);
  state.counters["neuron_steps_per_s"] = benchmark::Counter(1584.0 * steps * n, benchmark::Counter::kIsRate);
}

void BM_TrainPresentation(benchmark::State& state) { present(state, true, {neuroshard::bench::nordland_rates()}); }
void BM_TestPresentation(benchmark::State& state) { present(state, false, {neuroshard::bench::nordland_rates()}); }
// Training as an expert sees it: the block's 25 places in order, epoch after epoch (fewer spikes
// per presentation than one image shown again and again, whose winners keep winning).
void BM_TrainBlock(benchmark::State& state) { present(state, true, neuroshard::bench::block_rates()); }

// The named per-source-delay variant: one delay per input, each spike delivered as a whole row.
void BM_TrainBlockPerSourceDelays(benchmark::State& state) {
  present(state, true, neuroshard::bench::block_rates(), {.per_source_delays = true});
}
void BM_TestPresentationPerSourceDelays(benchmark::State& state) {
  present(state, false, {neuroshard::bench::nordland_rates()}, {.per_source_delays = true});
}
// The same variant on a 0.25 ms step (configs/variants/nordland-sw-per-source-delays-step-0.25.toml).
void BM_TrainBlockPerSourceDelaysStep025(benchmark::State& state) {
  present(state, true, neuroshard::bench::block_rates(), {.per_source_delays = true, .dt_ms = 0.25});
}
void BM_TestPresentationPerSourceDelaysStep025(benchmark::State& state) {
  present(state, false, {neuroshard::bench::nordland_rates()}, {.per_source_delays = true, .dt_ms = 0.25});
}

// Closed-form rests (Partition::run_relaxed), on the reference network and on the per-source variant.
void BM_TrainBlockClosedFormRest(benchmark::State& state) {
  present(state, true, neuroshard::bench::block_rates(), {.closed_form_rest = true});
}
void BM_TestPresentationClosedFormRest(benchmark::State& state) {
  present(state, false, {neuroshard::bench::nordland_rates()}, {.closed_form_rest = true});
}
void BM_TrainBlockPerSourceDelaysClosedFormRest(benchmark::State& state) {
  present(state, true, neuroshard::bench::block_rates(), {.per_source_delays = true, .closed_form_rest = true});
}
void BM_TestPresentationPerSourceDelaysClosedFormRest(benchmark::State& state) {
  present(state, false, {neuroshard::bench::nordland_rates()}, {.per_source_delays = true, .closed_form_rest = true});
}
// All three: per-source delays, the 0.25 ms step and closed-form rests
// (configs/variants/nordland-sw-per-source-delays-step-0.25-closed-form-rests.toml).
void BM_TrainBlockPerSourceDelaysStep025ClosedFormRest(benchmark::State& state) {
  present(state, true, neuroshard::bench::block_rates(),
          {.per_source_delays = true, .dt_ms = 0.25, .closed_form_rest = true});
}
void BM_TestPresentationPerSourceDelaysStep025ClosedFormRest(benchmark::State& state) {
  present(state, false, {neuroshard::bench::nordland_rates()},
          {.per_source_delays = true, .dt_ms = 0.25, .closed_form_rest = true});
}

BENCHMARK(BM_TrainPresentation)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TestPresentation)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TrainBlock)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_TrainBlockPerSourceDelays)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_TestPresentationPerSourceDelays)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TrainBlockPerSourceDelaysStep025)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_TestPresentationPerSourceDelaysStep025)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TrainBlockClosedFormRest)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_TestPresentationClosedFormRest)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TrainBlockPerSourceDelaysClosedFormRest)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_TestPresentationPerSourceDelaysClosedFormRest)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TrainBlockPerSourceDelaysStep025ClosedFormRest)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_TestPresentationPerSourceDelaysStep025ClosedFormRest)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
