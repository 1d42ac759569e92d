// One reference expert presented one real Nordland image (350 ms image + 150 ms rest, dt 0.1 ms)
// on one core, with STDP on (training) and off (test), and trained on a block of 25 images; the
// same for the named speed variants of the network (the table kCases). A
// synaptic event is one input spike reaching one excitatory neuron (the 784 x 400 plastic
// projection); the recurrent E->I and I->E deliveries are reported separately as recurrent_events.
#include <benchmark/benchmark.h>

#include "reference_expert_network.hpp"

namespace {

// Presents `images` in turn, one per iteration (a single image: the same one every time).
void present(benchmark::State& state, bool learning, const std::vector<std::vector<float>>& images,
             const neuroshard::bench::ReferenceExpertOptions& options = {}) {
  using namespace neuroshard;
  bench::ReferenceExpert expert(options);
  for (int warm = 0; warm < 3; ++warm) expert.present(images[0], true);  // past the synchronous first image
  const std::uint64_t plastic0 = expert.plastic.events(), all0 = expert.partition.synaptic_events();
  const Step step0 = expert.partition.now();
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
  if (events > 0) {  // a dark presentation has none
    state.counters["events_per_s"] = benchmark::Counter(events, benchmark::Counter::kIsRate);
    state.counters["ns_per_event"] =
        benchmark::Counter(events * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  }
  // Neuron-steps of the network as built (inputs included) over the steps it advanced, closed-form
  // rests included: simulated neuron time per second.
  double neurons = 0;
  for (const auto& population : expert.partition.populations()) neurons += static_cast<double>(population->size());
  const double steps = static_cast<double>(expert.partition.now() - step0);
  state.counters["neuron_steps_per_s"] = benchmark::Counter(neurons * steps, benchmark::Counter::kIsRate);
  if (options.closed_form_rest) state.counters["rest_steps_relaxed"] = expert.rest_steps_relaxed();
}

// What a benchmark shows: one image again and again, the 25 places of a training block in turn,
// or a dark image (every rate zero), whose presentation is the cost of stepping the network alone:
// no input spike, so no synaptic event, and every neuron still integrated on every step.
enum class Images { one, block, dark };

// One benchmark: a name, learning or not, the images shown in turn, and the expert's network.
struct Case {
  const char* name;
  bool learning;
  Images images;
  neuroshard::bench::ReferenceExpertOptions options;
  double min_time_s;
};

std::vector<std::vector<float>> images_of(Images images) {
  switch (images) {
    case Images::block: return neuroshard::bench::block_rates();
    case Images::dark: return {std::vector<float>(neuroshard::bench::nordland_rates().size(), 0.f)};
    default: return {neuroshard::bench::nordland_rates()};
  }
}

// Training as an expert sees it is the block: fewer spikes per presentation than one image shown
// again and again, whose winners keep winning. Beside the reference network: the named variants
// one input delay per input (whole rows), a 0.25 ms step
// (configs/variants/nordland-sw-per-source-delays-step-0.25.toml), closed-form rests
// (Partition::run_relaxed), and all three together
// (configs/variants/nordland-sw-per-source-delays-step-0.25-closed-form-rests.toml).
const Case kCases[] = {
    {"BM_TrainPresentation", true, Images::one, {}, 2.0},
    {"BM_TestPresentation", false, Images::one, {}, 2.0},
    {"BM_DarkPresentation", false, Images::dark, {}, 2.0},
    {"BM_TrainBlock", true, Images::block, {}, 4.0},
    {"BM_TrainBlockPerSourceDelays", true, Images::block, {.per_source_delays = true}, 4.0},
    {"BM_TestPresentationPerSourceDelays", false, Images::one, {.per_source_delays = true}, 2.0},
    {"BM_TrainBlockPerSourceDelaysStep025", true, Images::block, {.per_source_delays = true, .dt_ms = 0.25}, 4.0},
    {"BM_TestPresentationPerSourceDelaysStep025", false, Images::one, {.per_source_delays = true, .dt_ms = 0.25}, 2.0},
    {"BM_TrainBlockClosedFormRest", true, Images::block, {.closed_form_rest = true}, 4.0},
    {"BM_TestPresentationClosedFormRest", false, Images::one, {.closed_form_rest = true}, 2.0},
    {"BM_TrainBlockPerSourceDelaysClosedFormRest", true, Images::block,
     {.per_source_delays = true, .closed_form_rest = true}, 4.0},
    {"BM_TestPresentationPerSourceDelaysClosedFormRest", false, Images::one,
     {.per_source_delays = true, .closed_form_rest = true}, 2.0},
    {"BM_TrainBlockPerSourceDelaysStep025ClosedFormRest", true, Images::block,
     {.per_source_delays = true, .dt_ms = 0.25, .closed_form_rest = true}, 4.0},
    {"BM_TestPresentationPerSourceDelaysStep025ClosedFormRest", false, Images::one,
     {.per_source_delays = true, .dt_ms = 0.25, .closed_form_rest = true}, 2.0},
};

// The normalisation that starts every training presentation, alone: the reference expert's 784 x
// 400 input weights (rows sorted by delay, so the path for any synapse order), after training on
// one image so that the weights are not all alike.
void normalise(benchmark::State& state) {
  neuroshard::bench::ReferenceExpert expert;
  expert.present(neuroshard::bench::nordland_rates(), true);
  for (auto _ : state) neuroshard::models::normalise_incoming(expert.plastic.matrix(), 78.0);
  state.counters["ns_per_synapse"] = benchmark::Counter(static_cast<double>(expert.plastic.matrix().size()) * 1e-9,
                                                        benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("BM_NormaliseIncoming", normalise)->Unit(benchmark::kMicrosecond);
  for (const Case& c : kCases)
    benchmark::RegisterBenchmark(c.name, [&c](benchmark::State& state) {
      present(state, c.learning, images_of(c.images), c.options);
    })->Unit(benchmark::kMillisecond)->MinTime(c.min_time_s);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
